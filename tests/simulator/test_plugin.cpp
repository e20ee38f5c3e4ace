// The TabletopSimulator plugin in an in-process host over real DDS: first frame on connect, a push
// from a PushCommand, a new frame and a PushResult after it; a bad scene file fails the component.
#include <smx/component.h>
#include <smx/host.h>
#include <smx/scenario.h>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <fstream>
#include <mutex>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;

namespace {

// Sends one push (world frame) on the first ground truth, records what comes back.
class PushDriver : public smx::Component
{
  public:
    static void describe(smx::ManifestBuilder& m)
    {
        m.description("drives one push into the simulator (unit test)");
        m.input<smx::msg::LabeledPointCloud>("ground_truth");
        m.input<smx::msg::PushResult>("push_result");
        m.input<smx::msg::HandPose>("hand").optional();
        m.output<smx::msg::PushCommand>("push");
    }
    void onInit() override
    {
        push_.emplace(output<smx::msg::PushCommand>("push"));
        input<smx::msg::LabeledPointCloud>("ground_truth").onMessage([this](const smx::msg::LabeledPointCloud& c) {
            size_t labelled = 0;
            for (uint32_t l : c.labels())
                labelled += l == 1 ? 1 : 0;
            labelled_.push_back(labelled);
            width_ = c.width();
            ++clouds;
        });
        input<smx::msg::HandPose>("hand").onMessage([this](const smx::msg::HandPose&) { ++hands; });
        input<smx::msg::PushResult>("push_result").onMessage([this](const smx::msg::PushResult& r) {
            success = r.success();
            distance = r.distance_moved();
            message = r.message();
            cloudsAtResult = clouds.load();
            ++results;
        });
        every(0.05, [this] {
            if (clouds > 0 && !sent_ && push_->subscribers() > 0) {
                smx::msg::PushCommand cmd;
                cmd.header().frame_id("world");
                cmd.contact_point().x(-0.08); // 3 cm before the one_box box's nearest corner
                cmd.contact_point().y(0);
                cmd.contact_point().z(0.04);
                cmd.direction().x(1);
                cmd.distance(0.1);
                cmd.speed(0.1);
                push_->publish(cmd);
                sent_ = true;
            }
        });
    }
    std::atomic<int> clouds{0}, results{0}, hands{0}, cloudsAtResult{0};
    std::atomic<bool> success{false};
    std::atomic<double> distance{0};
    std::string message;
    std::vector<size_t> labelled_;
    uint32_t width_ = 0;

  private:
    std::optional<smx::Output<smx::msg::PushCommand>> push_;
    bool sent_ = false;
};

const bool registered = smx::registerComponent<PushDriver>("SimulatorTestPushDriver");

template <class Pred> bool eventually(Pred p, std::chrono::milliseconds timeout = 20s)
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (p()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return p();
}

std::string writeScenario(const std::string& scene, bool withDriver)
{
    const std::string path =
        "/tmp/smx_simulator_test_" + std::to_string(getpid()) + (withDriver ? "_a" : "_b") + ".yaml";
    std::ofstream f(path);
    f << "scenario: simulator_test\ncomponents:\n"
         "  - name: sim\n    type: TabletopSimulator\n    process: p\n"
         "    properties: {scene: "
      << scene
      << ", seed: 1}\n"
         "    inputs: {push: /simtest/push}\n"
         "    outputs: {cloud: /simtest/cloud, ground_truth: /simtest/truth, hand: /simtest/hand, push_result: "
         "/simtest/result}\n";
    if (withDriver)
        f << "  - name: driver\n    type: SimulatorTestPushDriver\n    process: p\n"
             "    inputs: {ground_truth: /simtest/truth, push_result: /simtest/result, hand: /simtest/hand}\n"
             "    outputs: {push: /simtest/push}\n";
    return path;
}

void loadSimulatorPlugin()
{
    const auto errors = smx::loadPluginFiles({SMX_PLUGIN_BUILD_DIR "/libsmx_simulator_plugin.so"});
    for (const auto& e : errors)
        FAIL(e);
}

} // namespace

TEST_CASE("plugin: a frame on connect, a push, a PushResult and a new frame after it", "[plugin]")
{
    REQUIRE(registered);
    loadSimulatorPlugin();
    const std::string file = writeScenario(SMX_SCENES_DIR "/one_box.yaml", true);
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    const int domain = 150 + static_cast<int>(getpid() % 50);
    smx::Host host(s, "p", domain);
    host.start();
    auto* driver = dynamic_cast<PushDriver*>(host.instance("driver"));
    REQUIRE(driver);
    REQUIRE(eventually([&] { return driver->results > 0; }));
    CHECK(driver->success);
    CHECK(driver->distance == Approx(0.1));
    CHECK_THAT(driver->message, Catch::Contains("touched object(s) 1"));
    CHECK(driver->hands >= 3);
    REQUIRE(eventually([&] { return driver->clouds >= 2; }));
    CHECK(driver->cloudsAtResult >= 2); // the new frame is published before the result
    CHECK(driver->width_ == 640);
    CHECK(driver->labelled_.front() > 1000); // the box is in view
    host.stop();
    std::remove(file.c_str());
}

TEST_CASE("plugin: a bad scene file puts the simulator in failed", "[plugin]")
{
    loadSimulatorPlugin();
    const std::string bad = "/tmp/smx_simulator_bad_scene_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(bad) << "objects:\n  - mass: heavy\n    shapes: [{type: box, size: [0.1, 0.1, 0.1]}]\n";
    const std::string file = writeScenario(bad, false);
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    smx::Host host(s, "p", 150 + static_cast<int>(getpid() % 50));
    host.start();
    CHECK(eventually([&] { return host.state("sim") == smx::State::Failed; }, 5s));
    host.stop();
    std::remove(file.c_str());
    std::remove(bad.c_str());
}
