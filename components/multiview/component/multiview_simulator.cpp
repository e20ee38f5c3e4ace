// MultiViewSimulator: the simulated multi-view work cell of the data set smx_datasets_multiview
// (smx/datasets/multiview.h) behind ports: each shot one catalogue object on the table, three cameras with
// their checkers, one lighting.
#include <smx/component.h>

#include <smx/perception/eigen.h>
#include <smx/msg/types.h>
#include <smx/datasets/multiview.h>

#include <fmt/format.h>

#include <chrono>
#include <optional>

namespace smx::multiview {

using namespace smx::datasets;

namespace {

enum class LightingChoice { Standard, Dark, Bright, Cycle };
const std::vector<std::pair<std::string, LightingChoice>> kLightingChoices = {{"standard", LightingChoice::Standard},
                                                                              {"dark", LightingChoice::Dark},
                                                                              {"bright", LightingChoice::Bright},
                                                                              {"cycle", LightingChoice::Cycle}};

// What the component's properties set: the samples' options (smx/datasets/multiview.h) and the plugin's own: the
// objects, the light, the pace, the faults it can show.
struct Settings
{
    SampleOptions sample;         // checker, seed
    std::vector<int64_t> objects; // catalogue ids (empty: all)
    LightingChoice lighting = LightingChoice::Cycle;
    double rate_hz = 1.0;
    uint64_t shots = 0; // 0: no end
    int first_pose = 100;
    int missing_camera = -1;  // -1: none
    uint64_t empty_every = 0; // 0: never
    int wait_for_subscribers = 1;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("objects", &Settings::objects).description("catalogue ids shown in turn (0..39; empty: all)");
        b.bindEnum("lighting", &Settings::lighting, kLightingChoices)
            .description("the light of every shot, or standard, dark, bright in turn (objects in turn too)");
        b.bind("rate_hz", &Settings::rate_hz).unit("Hz").range(0.01, 100).description("shots per second");
        b.bind("shots", &Settings::shots).range(0, 1e9).description("shots before it stops (0: no end)");
        b.bind<uint64_t>("seed", [](Settings& s) -> uint64_t& { return s.sample.seed; })
            .range(0, 1e15)
            .description("seed of poses, light variation and noise");
        b.bind("first_pose", &Settings::first_pose)
            .range(0, 1e9)
            .description("pose number of the first shot (the model was trained on poses 0-9 of each lighting)");
        b.bind<bool>("checker", [](Settings& s) -> bool& { return s.sample.checker; })
            .description("the colour checkers on the table (false: none, for the no-checker state)");
        b.bind("missing_camera", &Settings::missing_camera)
            .range(-1, 2)
            .description("this camera publishes nothing (-1: none), for the missing-view state");
        b.bind("empty_every", &Settings::empty_every)
            .range(0, 1e9)
            .description("every Nth shot shows the bare table (0: never), for the empty-cluster state");
        b.bind("wait_for_subscribers", &Settings::wait_for_subscribers)
            .range(0, 1000)
            .description("start shooting once every camera output has this many readers");
    });
}

const std::string& choiceName(LightingChoice c)
{
    for (const auto& [name, choice] : kLightingChoices)
        if (choice == c) return name;
    throw std::logic_error("lighting without a name");
}

} // namespace

class MultiViewSimulatorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("The multi-view work cell (Mustafa et al., section IV-A), simulated: three Kinect-like cameras "
                      "about 120 deg apart with known extrinsics and their own colour responses, a 24-patch colour "
                      "checker before each, standard, dark or bright light; each shot one of the 40 catalogue objects "
                      "in a random resting pose");
        for (int k = 0; k < 3; ++k)
            m.output<msg::CameraView>("camera" + std::to_string(k))
                .description(fmt::format("camera {}'s view: organized 320 x 240 cloud, camera frame, its pose", k));
        m.output<msg::ObjectPose>("truth").description(
            "the shot's object and its pose (world frame; stamped as its views), for evaluation; none for a bare table");
        bindings().declare(m);
    }

    void onInit() override
    {
        for (int k = 0; k < 3; ++k)
            cameras_.emplace_back(output<msg::CameraView>("camera" + std::to_string(k)));
        truth_.emplace(output<msg::ObjectPose>("truth"));
        applyProperties(bindings(), settings_);
        for (int64_t id : settings_.objects) {
            if (id < 0 || id >= int64_t(catalogue().size()))
                throw std::invalid_argument(fmt::format("property objects: {} is no catalogue id (0..{})", id, catalogue().size() - 1));
            objects_.push_back(int(id));
        }
        if (objects_.empty())
            for (const CatalogueObject& o : catalogue())
                objects_.push_back(o.id);
        settings_.sample.organized = true;
        log().info("{} object(s), lighting {}, checker {}, {}", objects_.size(), choiceName(settings_.lighting),
                   settings_.sample.checker ? "on" : "off",
                   settings_.missing_camera >= 0 ? fmt::format("camera {} missing", settings_.missing_camera)
                                                 : std::string("three cameras"));
        timer_ = every(1.0 / settings_.rate_hz, [this] { tick(); });
    }

  private:
    void tick()
    {
        for (auto& c : cameras_)
            if (c.subscribers() < settings_.wait_for_subscribers) return;
        const uint64_t n = ++shot_;
        const size_t count = objects_.size();
        const CatalogueObject& object = catalogue()[size_t(objects_[(n - 1) % count])];
        Lighting light = Lighting::Standard;
        if (settings_.lighting == LightingChoice::Cycle) light = kLightings[(n - 1) % 3];
        if (settings_.lighting == LightingChoice::Dark) light = Lighting::Dark;
        if (settings_.lighting == LightingChoice::Bright) light = Lighting::Bright;
        SampleOptions o = settings_.sample;
        o.object = !(settings_.empty_every > 0 && n % settings_.empty_every == 0);
        const auto t0 = std::chrono::steady_clock::now();
        const Sample s = renderSample(object, light, settings_.first_pose + int(n - 1), rig_, o);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const int64_t stamp = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        for (int k = 0; k < 3; ++k) {
            if (k == settings_.missing_camera) continue;
            const View& v = s.views[size_t(k)];
            msg::CameraView m;
            m.header().stamp_ns(stamp);
            m.header().frame_id("camera" + std::to_string(k));
            m.camera("camera" + std::to_string(k));
            m.shot(n);
            m.camera_pose(perception::toMsg(v.camera_pose.cast<double>()));
            m.width(v.width), m.height(v.height), m.xyz(v.xyz), m.rgb(v.rgb);
            m.calibration("none"), m.calibration_residual(-1);
            cameras_[size_t(k)].publish(m);
        }
        if (o.object) {
            msg::ObjectPose t;
            t.header().stamp_ns(stamp);
            t.header().frame_id("world");
            t.object_id(uint32_t(object.id));
            t.placement(perception::toMsg(s.pose));
            t.centre(perception::toMsg(Eigen::Vector3d(s.pose.translation())));
            truth_->publish(t);
        }
        setMetric("shots", std::to_string(n));
        log().info("shot #{}: {} under {} light ({:.0f} ms)", n,
                   o.object ? fmt::format("'{}' ({})", object.name, object.id) : std::string("the bare table"), lightingName(light), ms);
        if (settings_.shots > 0 && n >= settings_.shots) {
            cancel(timer_);
            log().info("all {} shots published", settings_.shots);
        }
    }

    std::vector<Output<msg::CameraView>> cameras_;
    std::optional<Output<msg::ObjectPose>> truth_;
    std::vector<int> objects_;
    Settings settings_;
    Rig rig_ = makeRig();
    uint64_t shot_ = 0;
    TimerId timer_{};
};

} // namespace smx::multiview

SMX_REGISTER_COMPONENT(smx::multiview::MultiViewSimulatorComponent, "MultiViewSimulator")
