// Lifecycle transitions of components in an in-process host, driven by real DDS matching.
#include "../support/eventually.h"

#include <smx/component.h>
#include <smx/dds.h>
#include <smx/host.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include <fstream>
#include <mutex>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;

namespace {

std::mutex eventsMutex;
std::vector<std::string> events;

void record(const std::string& e)
{
    std::lock_guard<std::mutex> lock(eventsMutex);
    events.push_back(e);
}

std::vector<std::string> recorded()
{
    std::lock_guard<std::mutex> lock(eventsMutex);
    return events;
}

// Records its hooks; counts messages; throws in onConnect when told to.
class Recorder : public smx::Component
{
  public:
    static void describe(smx::ManifestBuilder& m)
    {
        m.description("records lifecycle hooks (unit test)");
        m.input<smx::msg::Payload>("in");
        m.property("throw_on_connect", false);
    }
    void onInit() override
    {
        record(name() + ":init");
        throw_ = property<bool>("throw_on_connect");
        input<smx::msg::Payload>("in").onMessage([this](const smx::msg::Payload&) {
            if (std::this_thread::get_id() == mainThread) record("callback on the main thread");
            ++received;
        });
    }
    void onConnect() override
    {
        record(name() + ":connect");
        if (throw_) throw std::runtime_error("boom");
    }
    void onDisconnect() override { record(name() + ":disconnect"); }
    void onExit() override { record(name() + ":exit"); }

    static std::thread::id mainThread;
    std::atomic<int> received{0};

  private:
    bool throw_ = false;
};
std::thread::id Recorder::mainThread;

const bool registered = smx::registerComponent<Recorder>("UnitRecorder");

using smx::test::eventually;

std::string writeScenario()
{
    std::string path = "/tmp/smx_unit_lifecycle_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << "scenario: lifecycle\n"
                           "components:\n"
                           "  - name: good\n"
                           "    type: UnitRecorder\n"
                           "    process: p\n"
                           "    inputs: {in: /unit/lifecycle}\n"
                           "  - name: bad\n"
                           "    type: UnitRecorder\n"
                           "    process: p\n"
                           "    properties: {throw_on_connect: true}\n"
                           "    inputs: {in: /unit/lifecycle}\n";
    return path;
}

}  // namespace

TEST_CASE("lifecycle: initialized, connected on a matched writer, disconnected when it goes, failed on a throw, exited")
{
    REQUIRE(registered);
    events.clear();
    Recorder::mainThread = std::this_thread::get_id();
    const std::string file = writeScenario();
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    const int domain = 90 + static_cast<int>(getpid() % 9);
    smx::Host host(s, "p", domain);
    host.start();
    CHECK(host.state("good") == smx::State::Initialized);
    CHECK(host.state("bad") == smx::State::Initialized);

    // A writer on the input's topic from another participant: both connect; `bad` throws.
    auto writerSide = std::make_unique<smx::dds::Participant>(domain);
    auto* writer = writerSide->createWriter("/unit/lifecycle", smx::msg::typeOf<smx::msg::Payload>());
    REQUIRE(eventually([&] { return host.state("good") == smx::State::Connected; }));
    REQUIRE(eventually([&] { return host.state("bad") == smx::State::Failed; }));

    // Messages reach the component on its own thread.
    auto* good = dynamic_cast<Recorder*>(host.instance("good"));
    REQUIRE(good);
    REQUIRE(eventually([&] {
        eprosima::fastdds::dds::PublicationMatchedStatus st;
        writer->get_publication_matched_status(st);
        return st.current_count >= 2;
    }));
    smx::msg::Payload m;
    m.header().seq(1);
    m.header().stamp_ns(smx::msg::nowNs());
    REQUIRE(writer->write(&m));
    CHECK(eventually([&] { return good->received > 0; }));

    // The writer goes away: disconnected; the failed one stays failed.
    writerSide->deleteWriter(writer);
    REQUIRE(eventually([&] { return host.state("good") == smx::State::Disconnected; }));
    CHECK(host.state("bad") == smx::State::Failed);
    writer = writerSide->createWriter("/unit/lifecycle", smx::msg::typeOf<smx::msg::Payload>());
    REQUIRE(eventually([&] { return host.state("good") == smx::State::Connected; }));

    host.stop();
    CHECK(host.state("good") == smx::State::Exited);
    auto ev = recorded();
    std::vector<std::string> goodEvents;
    for (const auto& e : ev) {
        if (e.rfind("good:", 0) == 0) goodEvents.push_back(e);
    }
    CHECK(goodEvents == std::vector<std::string>{"good:init", "good:connect", "good:disconnect", "good:connect",
                                                 "good:exit"});
    CHECK(std::find(ev.begin(), ev.end(), "bad:connect") != ev.end());
    CHECK(std::find(ev.begin(), ev.end(), "callback on the main thread") == ev.end());
    writerSide.reset();
    unlink(file.c_str());
}

namespace {

// Two required inputs; counts what arrives on `a`.
class TwoInputs : public smx::Component
{
  public:
    static void describe(smx::ManifestBuilder& m)
    {
        m.description("two required inputs (unit test)");
        m.input<smx::msg::Payload>("a");
        m.input<smx::msg::Payload>("b");
    }
    void onInit() override
    {
        input<smx::msg::Payload>("a").onMessage([this](const smx::msg::Payload&) {
            if (!connected) record("a delivered before onConnect");
            ++received;
        });
        input<smx::msg::Payload>("b").onMessage([](const smx::msg::Payload&) {});
    }
    void onConnect() override { connected = true; }
    std::atomic<bool> connected{false};
    std::atomic<int> received{0};
};

const bool twoRegistered = smx::registerComponent<TwoInputs>("UnitTwoInputs");

}  // namespace

TEST_CASE("samples that arrive before every required input is matched are delivered after onConnect")
{
    REQUIRE(twoRegistered);
    events.clear();
    const std::string file = "/tmp/smx_unit_two_inputs_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(file) << "scenario: two\ncomponents:\n  - name: two\n    type: UnitTwoInputs\n"
                           "    inputs: {a: /unit/two/a, b: /unit/two/b}\n";
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    const int domain = 80 + static_cast<int>(getpid() % 9);
    smx::Host host(s, "two", domain);
    host.start();
    smx::dds::Participant other(domain);
    auto* a = other.createWriter("/unit/two/a", smx::msg::typeOf<smx::msg::Payload>());
    REQUIRE(eventually([&] {
        eprosima::fastdds::dds::PublicationMatchedStatus st;
        a->get_publication_matched_status(st);
        return st.current_count >= 1;
    }));
    smx::msg::Payload m;
    for (int i = 0; i < 3; ++i) REQUIRE(a->write(&m));
    std::this_thread::sleep_for(200ms);
    CHECK(host.state("two") == smx::State::Initialized);  // b has no writer yet
    other.createWriter("/unit/two/b", smx::msg::typeOf<smx::msg::Payload>());
    REQUIRE(eventually([&] { return host.state("two") == smx::State::Connected; }));
    auto* two = dynamic_cast<TwoInputs*>(host.instance("two"));
    REQUIRE(two);
    CHECK(eventually([&] { return two->received == 3; }));
    auto ev = recorded();
    CHECK(std::find(ev.begin(), ev.end(), "a delivered before onConnect") == ev.end());
    host.stop();
    unlink(file.c_str());
}
