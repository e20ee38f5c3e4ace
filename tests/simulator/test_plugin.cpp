// The TabletopSimulator plugin in an in-process host over real DDS: first frame on connect, a push
// from a PushCommand, a new frame and a PushResult after it; a bad scene file fails the component.
#include "../support/eventually.h"

#include <algorithm>
#include <smx/component.h>
#include <smx/host.h>
#include <smx/scenario.h>

#include <smx/msg/types.h>
#include <smx/simulator/scene.h>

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
            stamps_.push_back(c.header().stamp_ns());
            width_ = c.width();
            ++clouds;
        });
        input<smx::msg::HandPose>("hand").onMessage([this](const smx::msg::HandPose&) { ++hands; });
        input<smx::msg::PushResult>("push_result").onMessage([this](const smx::msg::PushResult& r) {
            success = r.success();
            distance = r.distance_moved();
            message = r.message();
            cloudsAtResult = clouds.load();
            resultCloudStamp = r.cloud_stamp_ns();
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
    std::vector<int64_t> stamps_;  // of the ground truth, the stamp of its cloud
    std::atomic<int64_t> resultCloudStamp{0};
    uint32_t width_ = 0;

  private:
    std::optional<smx::Output<smx::msg::PushCommand>> push_;
    bool sent_ = false;
};

const bool registered = smx::registerComponent<PushDriver>("SimulatorTestPushDriver");

// Sends one grasp (world frame) on the first image, then an object motion once the grasp's outcome is
// in; records images, hands in the camera frame and the outcome.
class GraspDriver : public smx::Component
{
  public:
    static void describe(smx::ManifestBuilder& m)
    {
        m.description("drives one grasp and one object motion into the simulator (unit test)");
        m.input<smx::msg::Image>("image");
        m.input<smx::msg::HandPose>("hand_camera");
        m.input<smx::msg::GraspOutcome>("grasp_outcome");
        m.input<smx::msg::LabeledPointCloud>("ground_truth").optional();
        m.output<smx::msg::GraspCommand>("grasp");
        m.output<smx::msg::ObjectMotionCommand>("object_motion");
    }
    void onInit() override
    {
        grasp_.emplace(output<smx::msg::GraspCommand>("grasp"));
        motion_.emplace(output<smx::msg::ObjectMotionCommand>("object_motion"));
        input<smx::msg::Image>("image").onMessage([this](const smx::msg::Image& i) {
            std::lock_guard<std::mutex> lock(m);
            width = i.width();
            height = i.height();
            encoding = i.encoding();
            dataSize = i.data().size();
            ++images;
        });
        input<smx::msg::HandPose>("hand_camera").onMessage([this](const smx::msg::HandPose& h) {
            std::lock_guard<std::mutex> lock(m);
            handFrame = h.header().frame_id();
            fingertips = h.fingertips().size();
            handZ = h.palm().position().z();
            ++hands;
        });
        input<smx::msg::GraspOutcome>("grasp_outcome").onMessage([this](const smx::msg::GraspOutcome& o) {
            std::lock_guard<std::mutex> lock(m);
            success = o.success();
            outcomeMessage = o.message();
            imagesAtOutcome = images.load();
            ++outcomes;
        });
        input<smx::msg::LabeledPointCloud>("ground_truth").onMessage([this](const smx::msg::LabeledPointCloud&) {
            ++clouds;
        });
        every(0.05, [this] {
            if (images > 0 && !sentGrasp_ && grasp_->subscribers() > 0) {
                smx::msg::GraspCommand c;
                c.header().frame_id("world");
                auto set = [](const smx::simulator::Pose& p, smx::msg::Pose& out) {
                    out.position().x(p.position.x());
                    out.position().y(p.position.y());
                    out.position().z(p.position.z());
                    out.orientation().x(p.orientation.x());
                    out.orientation().y(p.orientation.y());
                    out.orientation().z(p.orientation.z());
                    out.orientation().w(p.orientation.w());
                };
                set(pregrasp, c.pregrasp());
                set(graspPose, c.grasp());
                c.speed(0.1);
                grasp_->publish(c);
                sentGrasp_ = true;
            }
            if (outcomes > 0 && clouds >= 2 && !sentMotion_ && motion_->subscribers() > 0) {
                imagesBeforeMotion = images.load();
                smx::msg::ObjectMotionCommand c;
                c.object_id(2);
                c.displacement().x(0.03);
                c.duration(0.5);
                motion_->publish(c);
                sentMotion_ = true;
            }
        });
    }
    static inline smx::simulator::Pose pregrasp, graspPose;
    std::mutex m;
    std::atomic<int> images{0}, hands{0}, outcomes{0}, clouds{0}, imagesAtOutcome{0}, imagesBeforeMotion{0};
    uint32_t width = 0, height = 0;
    size_t dataSize = 0, fingertips = 0;
    std::string encoding, handFrame, outcomeMessage;
    double handZ = 0;
    bool success = false;

  private:
    std::optional<smx::Output<smx::msg::GraspCommand>> grasp_;
    std::optional<smx::Output<smx::msg::ObjectMotionCommand>> motion_;
    bool sentGrasp_ = false, sentMotion_ = false;
};

const bool graspRegistered = smx::registerComponent<GraspDriver>("SimulatorTestGraspDriver");

using smx::test::eventually;

// `more`: more of the simulator's properties, as "key: value, ...".
std::string writeScenario(const std::string& scene, bool withDriver, const std::string& more = "")
{
    const std::string path =
        "/tmp/smx_simulator_test_" + std::to_string(getpid()) + (withDriver ? "_a" : "_b") + ".yaml";
    std::ofstream f(path);
    f << "scenario: simulator_test\ncomponents:\n"
         "  - name: sim\n    type: TabletopSimulator\n    process: p\n"
         "    properties: {scene: "
      << scene << (more.empty() ? "" : ", " + more)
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
    const auto errors = smx::loadPluginFiles({SMX_PLUGIN_BUILD_DIR "/libsmx_simulator_component.so"});
    for (const auto& e : errors)
        FAIL(e);
}

// Whether the simulator of scenario `file` (writeScenario's, without the driver) goes to failed; the
// file is removed.
bool simulatorFails(const std::string& file)
{
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    smx::Host host(s, "p", 150 + static_cast<int>(getpid() % 50));
    host.start();
    const bool failed = eventually([&] { return host.state("sim") == smx::State::Failed; }, 5s);
    host.stop();
    std::remove(file.c_str());
    return failed;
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
    // The result names the frame after the push by its stamp, which its ground truth carries too.
    CHECK(driver->resultCloudStamp != 0);
    CHECK(driver->resultCloudStamp != driver->stamps_.front());
    CHECK(std::find(driver->stamps_.begin(), driver->stamps_.end(), driver->resultCloudStamp.load()) !=
          driver->stamps_.end());
    CHECK(driver->width_ == 640);
    CHECK(driver->labelled_.front() > 1000); // the box is in view
    host.stop();
    std::remove(file.c_str());
}

TEST_CASE("plugin: a grasp over DDS: images, hands in the camera frame, a successful GraspOutcome, an object "
          "motion gives images too",
          "[plugin][grasp]")
{
    REQUIRE(graspRegistered);
    loadSimulatorPlugin();
    const smx::simulator::Scene scene = smx::simulator::loadScene(SMX_SCENES_DIR "/grasping/can.yaml");
    const auto poses = smx::simulator::graspPoses(scene, scene.grasps.front()); // centred: succeeds
    GraspDriver::pregrasp = poses.pregrasp;
    GraspDriver::graspPose = poses.grasp;
    const std::string file = "/tmp/smx_simulator_test_" + std::to_string(getpid()) + "_g.yaml";
    std::ofstream(file) << "scenario: simulator_grasp_test\ncomponents:\n"
                           "  - name: sim\n    type: TabletopSimulator\n    process: p\n"
                           "    properties: {scene: " SMX_SCENES_DIR "/grasping/can.yaml, real_time_factor: 4}\n"
                           "    inputs: {grasp: /simg/grasp, object_motion: /simg/motion}\n"
                           "    outputs: {image: /simg/image, hand_camera: /simg/hand_camera, grasp_outcome: "
                           "/simg/outcome, ground_truth: /simg/truth}\n"
                           "  - name: driver\n    type: SimulatorTestGraspDriver\n    process: p\n"
                           "    inputs: {image: /simg/image, hand_camera: /simg/hand_camera, grasp_outcome: "
                           "/simg/outcome, ground_truth: /simg/truth}\n"
                           "    outputs: {grasp: /simg/grasp, object_motion: /simg/motion}\n";
    smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    smx::Host host(s, "p", 150 + static_cast<int>(getpid() % 50));
    host.start();
    auto* driver = dynamic_cast<GraspDriver*>(host.instance("driver"));
    REQUIRE(driver);
    REQUIRE(eventually([&] { return driver->outcomes > 0; }, 30s));
    {
        std::lock_guard<std::mutex> lock(driver->m);
        INFO(driver->outcomeMessage);
        CHECK(driver->success);
        CHECK(driver->width == 640);
        CHECK(driver->height == 480);
        CHECK(driver->encoding == "rgb8");
        CHECK(driver->dataSize == 640u * 480u * 3u);
        CHECK(driver->handFrame == "camera");
        CHECK(driver->fingertips == 4);
        CHECK(driver->handZ > 0.3); // camera frame: the hand is ~0.9 m in front of the camera
    }
    CHECK(driver->imagesAtOutcome >= 12); // 0.1 m at 0.1 m/s at 15 Hz: 15 frames, plus the one on connect
    CHECK(driver->hands >= 12);
    // The world settles, a new cloud; then the object motion gives more images.
    REQUIRE(eventually([&] { return driver->imagesBeforeMotion > 0; }, 20s));
    REQUIRE(eventually([&] { return driver->images >= driver->imagesBeforeMotion + 7; }, 20s));
    host.stop();
    std::remove(file.c_str());
}

// The component is made of parts (table top, head camera, hand and object, grasping, scene graphs):
// together they declare the ports and properties the scenarios use, each once, with its default and unit.
TEST_CASE("plugin: the parts declare every port and property of TabletopSimulator once", "[plugin]")
{
    loadSimulatorPlugin();
    const smx::Manifest* m = smx::Registry::instance().find("TabletopSimulator");
    REQUIRE(m);
    std::vector<std::string> inputs, outputs, properties;
    for (const auto& p : m->inputs)
        inputs.push_back(p.name + (p.required ? "" : " (optional)"));
    for (const auto& p : m->outputs)
        outputs.push_back(p.name + " " + p.type->name);
    for (const auto& p : m->properties)
        properties.push_back(p.name + " = " + smx::formatValue(*p.defaultValue) + (p.unit.empty() ? "" : " " + p.unit));
    std::sort(inputs.begin(), inputs.end());
    std::sort(outputs.begin(), outputs.end());
    std::sort(properties.begin(), properties.end());
    CHECK(inputs == std::vector<std::string>{"grasp (optional)", "object_motion (optional)", "push (optional)"});
    CHECK(outputs == std::vector<std::string>{"cloud smx::msg::PointCloud", "grasp_outcome smx::msg::GraspOutcome",
                                              "ground_truth smx::msg::LabeledPointCloud", "hand smx::msg::HandPose",
                                              "hand_camera smx::msg::HandPose", "hand_fk smx::msg::HandPose",
                                              "image smx::msg::Image", "object smx::msg::ObjectPose",
                                              "object_camera smx::msg::ObjectPose", "push_result smx::msg::PushResult",
                                              "scene_graph smx::msg::SceneGraph"});
    CHECK(properties == std::vector<std::string>{"arm_shoulder = [0.45, -0.55, 0.35] m",
                                                 "camera_look_at = [0, 0, 0] m",
                                                 "camera_position = [0, -0.7, 0.7] m",
                                                 "cx = 319.5 px",
                                                 "cy = 239.5 px",
                                                 "ego_motion_deg = 1 deg",
                                                 "ego_motion_hz = 0.5 Hz",
                                                 "ego_motion_mm = 5 mm",
                                                 "fk_error_position = 0.02 m",
                                                 "fk_error_rotation_deg = 3 deg",
                                                 "fx = 525 px",
                                                 "fy = 525 px",
                                                 "height = 480 px",
                                                 "image_rate_hz = 15 Hz",
                                                 "localized_object = 1",
                                                 "noise = true",
                                                 "pusher_radius = 0.01 m",
                                                 "random_objects = 6",
                                                 "rate_hz = 0 Hz",
                                                 "real_time_factor = 1",
                                                 "render_threads = 2",
                                                 "scene = config/scenes/two_boxes.yaml",
                                                 "seed = 0",
                                                 "settle_time_limit = 5 s",
                                                 "shading = true",
                                                 "width = 640 px"});
}

TEST_CASE("plugin: a localized object not in the scene puts the simulator in failed", "[plugin]")
{
    loadSimulatorPlugin();
    CHECK(simulatorFails(writeScenario(SMX_SCENES_DIR "/one_box.yaml", false, "localized_object: 7")));
}

TEST_CASE("plugin: a bad scene file puts the simulator in failed", "[plugin]")
{
    loadSimulatorPlugin();
    const std::string bad = "/tmp/smx_simulator_bad_scene_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(bad) << "objects:\n  - mass: heavy\n    shapes: [{type: box, size: [0.1, 0.1, 0.1]}]\n";
    CHECK(simulatorFails(writeScenario(bad, false)));
    std::remove(bad.c_str());
}
