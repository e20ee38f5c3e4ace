// One plugin component in an in-process Host, fed and read over DDS by another participant (the
// pattern of tests/evaluator/plugin_tests.cpp, for the pairing tests of issue 26): writers and readers
// are matched on both sides before anything is sent (optional inputs too: the component's status says
// so), and outputs are awaited by count, never by time.
#pragma once

#include "eventually.h"

#include <smx/dds.h>
#include <smx/host.h>
#include <smx/plugin.h>
#include <smx/status_watcher.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <algorithm>
#include <optional>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace smx::test {

// One component's entry in a PluginRun's scenario, in process "p": properties, inputs and outputs are
// the insides of YAML flow maps ("a: 1, b: 2").
inline std::string componentEntry(const std::string& name, const std::string& type, const std::string& properties,
                                  const std::string& inputs, const std::string& outputs)
{
    return "  - name: " + name + "\n    type: " + type + "\n    process: p\n    properties: {" + properties +
           "}\n    inputs: {" + inputs + "}\n    outputs: {" + outputs + "}\n";
}

// A scenario of one process "p" holding the components given as YAML list entries (each "  - name: ...").
class PluginRun
{
  public:
    PluginRun(const std::string& plugin, const std::string& tag, const std::string& components)
        : file_("/tmp/smx_" + tag + "_" + std::to_string(getpid()) + ".yaml"),
          domain_(120 + static_cast<int>((getpid() + std::hash<std::string>()(tag)) % 100))
    {
        REQUIRE(loadPluginFiles({plugin}).empty());
        std::ofstream(file_) << "scenario: " << tag << "\ncomponents:\n" << components;
        scenario_.emplace(loadScenario(file_, Registry::instance()));
        host_.emplace(*scenario_, "p", domain_);
        host_->start();
        side_.emplace(domain_);
    }
    ~PluginRun()
    {
        host_->stop();
        for (auto* w : writers_)
            side_->deleteWriter(w);
        for (auto* r : readers_)
            side_->deleteReader(r);
        unlink(file_.c_str());
    }
    PluginRun(const PluginRun&) = delete;
    PluginRun& operator=(const PluginRun&) = delete;

    template <class T> eprosima::fastdds::dds::DataWriter* writer(const std::string& topic)
    {
        writers_.push_back(side_->createWriter(topic, msg::typeOf<T>()));
        topics_.push_back(topic);
        return writers_.back();
    }
    template <class T> eprosima::fastdds::dds::DataReader* reader(const std::string& topic)
    {
        readers_.push_back(side_->createReader(topic, msg::typeOf<T>()));
        topics_.push_back(topic);
        return readers_.back();
    }
    // Every writer and reader matched with the host's ports, on both sides, and `component` connected.
    void connect(const std::string& component)
    {
        StatusWatcher watcher(*side_);
        const bool portsMatched = watcher.waitFor(
            [&](const StatusWatcher::Statuses& all) {
                const auto it = all.find(component);
                if (it == all.end()) return false;
                for (const msg::PortStatus& port : it->second.ports())
                    if (std::count(topics_.begin(), topics_.end(), port.topic()) && port.matched() < 1) return false;
                return true;
            },
            std::chrono::seconds(60));
        if (!portsMatched) {
            const auto all = watcher.latest();
            const auto it = all.find(component);
            if (it == all.end()) FAIL("no status of " << component);
            for (const msg::PortStatus& port : it->second.ports())
                UNSCOPED_INFO(port.name() << " on " << port.topic() << ": " << port.matched() << " matched");
        }
        REQUIRE(portsMatched);
        REQUIRE(eventually([&] {
            for (auto* w : writers_) {
                eprosima::fastdds::dds::PublicationMatchedStatus st;
                w->get_publication_matched_status(st);
                if (st.current_count < 1) return false;
            }
            for (auto* r : readers_) {
                eprosima::fastdds::dds::SubscriptionMatchedStatus st;
                r->get_subscription_matched_status(st);
                if (st.current_count < 1) return false;
            }
            return true;
        }));
        REQUIRE(eventually([&] { return host_->state(component) == State::Connected; }));
    }
    State state(const std::string& component) const { return host_->state(component); }

  private:
    std::string file_;
    int domain_;
    std::optional<Scenario> scenario_;
    std::optional<Host> host_;
    std::optional<dds::Participant> side_;
    std::vector<eprosima::fastdds::dds::DataWriter*> writers_;
    std::vector<eprosima::fastdds::dds::DataReader*> readers_;
    std::vector<std::string> topics_; // of the writers and readers
};

// Takes samples from `r` until `n` have come (or 30 s went by: then fewer), in arrival order.
template <class T> std::vector<T> take(eprosima::fastdds::dds::DataReader* r, size_t n)
{
    std::vector<T> got;
    eventually([&] {
        T m;
        eprosima::fastdds::dds::SampleInfo info;
        while (got.size() < n && r->take_next_sample(&m, &info) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK)
            if (info.valid_data) got.push_back(m);
        return got.size() >= n;
    });
    return got;
}

// Takes `n` samples from `r` as take() does, each described by `describe` (a string to compare runs by).
template <class T, class Describe>
std::vector<std::string> takeDescribed(eprosima::fastdds::dds::DataReader* r, size_t n, Describe describe)
{
    std::vector<std::string> got;
    for (const T& m : take<T>(r, n))
        got.push_back(describe(m));
    return got;
}

template <class T> void write(eprosima::fastdds::dds::DataWriter* w, T m)
{
    REQUIRE(w->write(&m));
}

// How a pairing test feeds a component: each primary message then its partners, the partners first,
// or the partners a second after the primaries.
enum class Order { InOrder, PartnersFirst, PartnersLate };

// Sends primary(k) and partners(k) for k = 1..n in `order`.
template <class Primary, class Partners> void feed(Order order, int n, Primary primary, Partners partners)
{
    if (order == Order::PartnersFirst)
        for (int k = 1; k <= n; ++k)
            partners(k);
    for (int k = 1; k <= n; ++k) {
        primary(k);
        if (order == Order::InOrder) partners(k);
    }
    if (order == Order::PartnersLate) {
        std::this_thread::sleep_for(std::chrono::seconds(1));
        for (int k = 1; k <= n; ++k)
            partners(k);
    }
}

// The pairing tests' claim: `run(order)` (what a component published, fed in that order) gives the same
// in every order. Returns the in-order result for the test's own checks.
template <class Run> auto sameInEveryOrder(Run run)
{
    const auto inOrder = run(Order::InOrder);
    CHECK(run(Order::PartnersFirst) == inOrder);
    CHECK(run(Order::PartnersLate) == inOrder);
    return inOrder;
}

// A palm at (x, y, z) in `frame`, unrotated, no fingertips.
inline msg::HandPose handPose(int64_t stamp, const std::string& frame, double x, double y, double z)
{
    msg::HandPose h;
    h.header().stamp_ns(stamp);
    h.header().frame_id(frame);
    h.palm().position().x(x);
    h.palm().position().y(y);
    h.palm().position().z(z);
    h.palm().orientation().w(1.0);
    return h;
}

inline msg::Image image(int64_t stamp, const std::string& encoding, uint32_t width, uint32_t height,
                        std::vector<uint8_t> data)
{
    msg::Image m;
    m.header().stamp_ns(stamp);
    m.header().frame_id("camera");
    m.width(width);
    m.height(height);
    m.encoding(encoding);
    m.step(uint32_t(data.size() / height));
    m.data(std::move(data));
    return m;
}

} // namespace smx::test
