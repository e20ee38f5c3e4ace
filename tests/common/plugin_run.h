// One plugin component in an in-process Host, fed and read over DDS by another participant (the
// pattern of tests/evaluator/plugin_tests.cpp, for the pairing tests of issue 26): writers and readers
// are matched before anything is sent, and outputs are awaited by count, never by time.
#pragma once

#include <smx/dds.h>
#include <smx/host.h>
#include <smx/plugin.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include <chrono>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>

namespace smx::test {

template <class Pred> bool eventually(Pred p, std::chrono::milliseconds timeout = std::chrono::seconds(30))
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (p()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return p();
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
        return writers_.back();
    }
    template <class T> eprosima::fastdds::dds::DataReader* reader(const std::string& topic)
    {
        readers_.push_back(side_->createReader(topic, msg::typeOf<T>()));
        return readers_.back();
    }
    // Every writer and reader matched with the host's ports, and `component` connected.
    void connect(const std::string& component)
    {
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

template <class T> void write(eprosima::fastdds::dds::DataWriter* w, T m)
{
    REQUIRE(w->write(&m));
}

} // namespace smx::test
