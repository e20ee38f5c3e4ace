// MultiViewSimulator: the simulated multi-view work cell of smx_multiview_sim (dataset.h) behind ports:
// each shot one catalogue object on the table, three cameras with their checkers, one lighting.
#include <smx/component.h>

#include <smx/convert/eigen.h>
#include <smx/msg/types.h>
#include <smx/multiview/dataset.h>

#include <fmt/format.h>

#include <chrono>
#include <optional>

namespace smx::multiview {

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
        m.property("objects", std::vector<int64_t>{})
            .description("catalogue ids shown in turn (0..39; empty: all)");
        m.enumeration("lighting", "cycle", {"standard", "dark", "bright", "cycle"})
            .description("the light of every shot, or standard, dark, bright in turn (objects in turn too)");
        m.property("rate_hz", 1.0).unit("Hz").range(0.01, 100).description("shots per second");
        m.property("shots", 0).range(0, 1e9).description("shots before it stops (0: no end)");
        m.property("seed", 1).range(0, 1e15).description("seed of poses, light variation and noise");
        m.property("first_pose", 100)
            .range(0, 1e9)
            .description("pose number of the first shot (the model was trained on poses 0-9 of each lighting)");
        m.property("checker", true).description("the colour checkers on the table (false: none, for the no-checker state)");
        m.property("missing_camera", -1).range(-1, 2).description("this camera publishes nothing (-1: none), for the missing-view state");
        m.property("empty_every", 0).range(0, 1e9).description("every Nth shot shows the bare table (0: never), for the empty-cluster state");
        m.property("wait_for_subscribers", 1)
            .range(0, 1000)
            .description("start shooting once every camera output has this many readers");
    }

    void onInit() override
    {
        for (int k = 0; k < 3; ++k)
            cameras_.emplace_back(output<msg::CameraView>("camera" + std::to_string(k)));
        truth_.emplace(output<msg::ObjectPose>("truth"));
        for (int64_t id : property<std::vector<int64_t>>("objects")) {
            if (id < 0 || id >= int64_t(catalogue().size()))
                throw std::invalid_argument(fmt::format("property objects: {} is no catalogue id (0..{})", id, catalogue().size() - 1));
            objects_.push_back(int(id));
        }
        if (objects_.empty())
            for (const CatalogueObject& o : catalogue())
                objects_.push_back(o.id);
        lighting_ = property<std::string>("lighting");
        shots_ = uint64_t(property<int64_t>("shots"));
        options_.seed = uint64_t(property<int64_t>("seed"));
        options_.checker = property<bool>("checker");
        options_.organized = true;
        firstPose_ = int(property<int64_t>("first_pose"));
        missing_ = int(property<int64_t>("missing_camera"));
        emptyEvery_ = uint64_t(property<int64_t>("empty_every"));
        waitFor_ = int(property<int64_t>("wait_for_subscribers"));
        log().info("{} object(s), lighting {}, checker {}, {}", objects_.size(), lighting_, options_.checker ? "on" : "off",
                   missing_ >= 0 ? fmt::format("camera {} missing", missing_) : std::string("three cameras"));
        timer_ = every(1.0 / property<double>("rate_hz"), [this] { tick(); });
    }

  private:
    void tick()
    {
        for (auto& c : cameras_)
            if (c.subscribers() < waitFor_) return;
        const uint64_t n = ++shot_;
        const size_t count = objects_.size();
        const CatalogueObject& object = catalogue()[size_t(objects_[(n - 1) % count])];
        Lighting light = Lighting::Standard;
        if (lighting_ == "cycle") light = kLightings[(n - 1) % 3];
        if (lighting_ == "dark") light = Lighting::Dark;
        if (lighting_ == "bright") light = Lighting::Bright;
        SampleOptions o = options_;
        o.object = !(emptyEvery_ > 0 && n % emptyEvery_ == 0);
        const auto t0 = std::chrono::steady_clock::now();
        const Sample s = renderSample(object, light, firstPose_ + int(n - 1), rig_, o);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const int64_t stamp = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
        for (int k = 0; k < 3; ++k) {
            if (k == missing_) continue;
            const View& v = s.views[size_t(k)];
            msg::CameraView m;
            m.header().stamp_ns(stamp);
            m.header().frame_id("camera" + std::to_string(k));
            m.camera("camera" + std::to_string(k));
            m.shot(n);
            m.camera_pose(convert::toMsg(v.camera_pose.cast<double>()));
            m.width(v.width), m.height(v.height), m.xyz(v.xyz), m.rgb(v.rgb);
            m.calibration("none"), m.calibration_residual(-1);
            cameras_[size_t(k)].publish(m);
        }
        if (o.object) {
            msg::ObjectPose t;
            t.header().stamp_ns(stamp);
            t.header().frame_id("world");
            t.object_id(uint32_t(object.id));
            t.placement(convert::toMsg(s.pose));
            t.centre(convert::toMsg(Eigen::Vector3d(s.pose.translation())));
            truth_->publish(t);
        }
        setMetric("shots", std::to_string(n));
        log().info("shot #{}: {} under {} light ({:.0f} ms)", n,
                   o.object ? fmt::format("'{}' ({})", object.name, object.id) : std::string("the bare table"), lightingName(light), ms);
        if (shots_ > 0 && n >= shots_) {
            cancel(timer_);
            log().info("all {} shots published", shots_);
        }
    }

    std::vector<Output<msg::CameraView>> cameras_;
    std::optional<Output<msg::ObjectPose>> truth_;
    std::vector<int> objects_;
    std::string lighting_;
    SampleOptions options_;
    Rig rig_ = makeRig();
    uint64_t shot_ = 0, shots_ = 0, emptyEvery_ = 0;
    int firstPose_ = 100, missing_ = -1, waitFor_ = 1;
    TimerId timer_{};
};

} // namespace smx::multiview

SMX_REGISTER_COMPONENT(smx::multiview::MultiViewSimulatorComponent, "MultiViewSimulator")
