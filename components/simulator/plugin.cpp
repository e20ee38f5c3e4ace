// TabletopSimulator: a Bullet world of objects on a table, rendered as an organized RGB-D cloud
// with ground-truth labels; pushes from PushCommand move a kinematic pusher through it.
// The plugin only adapts smx_simulator (no DDS there) to ports and properties.
#include <smx/component.h>
#include <smx/msg/types.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/world.h>

#include <fmt/format.h>

#include <chrono>
#include <memory>
#include <optional>

namespace smx::simulator {

class TabletopSimulatorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Rigid-body table top on Bullet: renders an organized RGB-D cloud with Kinect-like noise and "
                      "ground-truth labels, and executes pushes with a kinematic pusher");
        m.input<msg::PushCommand>("push").optional().description(
            "pushes to execute (contact point, direction, distance, speed)");
        m.output<msg::PointCloud>("cloud").description("organized RGB-D cloud, camera frame, metres");
        m.output<msg::LabeledPointCloud>("ground_truth")
            .description("the same cloud with object id per pixel (0: table, background)");
        m.output<msg::HandPose>("hand").description("pusher (palm) poses along a push, world frame");
        m.output<msg::PushResult>("push_result").description("outcome of each push, after the world settled");
        m.property("scene", "config/scenes/two_boxes.yaml")
            .description("scene file, or 'random' for a seeded random scene");
        m.property("seed", 0).range(0, 1e15).description("seed of the noise and of the random scene");
        m.property("random_objects", 6).range(1, 20).description("objects in a random scene (scene: random)");
        m.property("width", 640).unit("px").range(1, 4096).description("image width");
        m.property("height", 480).unit("px").range(1, 4096).description("image height");
        m.property("fx", 525.0).unit("px").range(1, 1e5).description("focal length x");
        m.property("fy", 525.0).unit("px").range(1, 1e5).description("focal length y");
        m.property("cx", 319.5).unit("px").range(-1e5, 1e5).description("principal point x");
        m.property("cy", 239.5).unit("px").range(-1e5, 1e5).description("principal point y");
        m.property("camera_position", std::vector<double>{0, -0.7, 0.7})
            .unit("m")
            .description("camera position, world frame");
        m.property("camera_look_at", std::vector<double>{0, 0, 0})
            .unit("m")
            .description("point the optical axis goes through, world frame");
        m.property("noise", true).description("Kinect-like depth noise and disparity quantization");
        m.property("shading", true).description("shade colours by a light from above (off: the scene's flat colours)");
        m.property("rate_hz", 0.0)
            .unit("Hz")
            .range(0, 100)
            .description("republish the current frame at this rate (0: only on connect and after pushes)");
        m.property("pusher_radius", 0.01).unit("m").range(0.001, 0.1).description("radius of the pusher sphere");
        m.property("settle_time_limit", 5.0)
            .unit("s")
            .range(0.01, 60)
            .description("simulated time to wait for the world to come to rest");
    }

    void onInit() override
    {
        cloudOut_.emplace(output<msg::PointCloud>("cloud"));
        truthOut_.emplace(output<msg::LabeledPointCloud>("ground_truth"));
        handOut_.emplace(output<msg::HandPose>("hand"));
        resultOut_.emplace(output<msg::PushResult>("push_result"));

        const std::string scenePath = property<std::string>("scene");
        const auto seed = static_cast<uint64_t>(property<int64_t>("seed"));
        Scene scene;
        if (scenePath == "random") {
            RandomSceneOptions ro;
            ro.minObjects = ro.maxObjects = static_cast<int>(property<int64_t>("random_objects"));
            scene = randomScene(seed, ro);
        } else {
            scene = loadScene(scenePath); // SceneError names file, line and key: the component fails with it
        }
        world_ = std::make_unique<World>(scene);
        const SettleResult s = world_->settle(property<double>("settle_time_limit"));

        Camera cam;
        cam.width = static_cast<int>(property<int64_t>("width"));
        cam.height = static_cast<int>(property<int64_t>("height"));
        cam.fx = property<double>("fx");
        cam.fy = property<double>("fy");
        cam.cx = property<double>("cx");
        cam.cy = property<double>("cy");
        cam.pose = Camera::lookAt(vec3("camera_position"), vec3("camera_look_at"));
        NoiseOptions noise;
        noise.enabled = property<bool>("noise");
        noise.seed = seed;
        noise.shading = property<bool>("shading");
        renderer_.emplace(cam, noise);
        pusherRadius_ = property<double>("pusher_radius");
        settleLimit_ = property<double>("settle_time_limit");
        log().info("scene '{}': {} objects, settled {} after {:.2f} s simulated", scene.name, scene.objects.size(),
                   s.settled ? "yes" : "no", s.time);
        setMetric("scene", scene.name);

        input<msg::PushCommand>("push").onMessage([this](const msg::PushCommand& c) { onPush(c); });
        // Topics are volatile: a reader that matches later gets the current frame once it is seen.
        every(0.05, [this] {
            const int readers = cloudOut_->subscribers() + truthOut_->subscribers();
            if (readers > readers_) publishFrame();
            readers_ = readers;
        });
        const double rate = property<double>("rate_hz");
        if (rate > 0) every(1.0 / rate, [this] { publishFrame(); });
    }

    void onConnect() override
    {
        if (frame_.xyz.empty()) renderAndPublish();
    }

  private:
    Eigen::Vector3d vec3(const std::string& name) const
    {
        const auto v = property<std::vector<double>>(name);
        if (v.size() != 3) throw std::invalid_argument("property " + name + ": expected 3 numbers [x, y, z]");
        return {v[0], v[1], v[2]};
    }

    // Returns the render time, ms.
    double renderAndPublish()
    {
        const auto t0 = std::chrono::steady_clock::now();
        frame_ = renderer_->render(*world_);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        setMetric("render_ms", fmt::format("{:.1f}", ms));
        setMetric("valid_points", std::to_string(frame_.valid()));
        fillMessages();
        publishFrame();
        return ms;
    }

    // The messages are filled once per rendered frame; republishing only stamps and sends them.
    void fillMessages()
    {
        cloud_.header().frame_id("camera");
        cloud_.width(frame_.width);
        cloud_.height(frame_.height);
        cloud_.xyz() = frame_.xyz;
        cloud_.rgb() = frame_.rgb;
        truth_.header().frame_id("camera");
        truth_.width(frame_.width);
        truth_.height(frame_.height);
        truth_.xyz() = frame_.xyz;
        truth_.rgb() = frame_.rgb;
        truth_.labels() = frame_.labels;
    }

    void publishFrame()
    {
        if (frame_.xyz.empty()) return;
        cloud_.header().stamp_ns(0);
        truth_.header().stamp_ns(0);
        cloudOut_->publish(cloud_);
        truthOut_->publish(truth_);
        readers_ = cloudOut_->subscribers() + truthOut_->subscribers();
    }

    // Contact point and direction are in header.frame_id: "world" (or "table"), else the camera frame.
    void onPush(const msg::PushCommand& c)
    {
        const bool world = c.header().frame_id() == "world" || c.header().frame_id() == "table";
        const Eigen::Isometry3d T = world ? Eigen::Isometry3d::Identity() : renderer_->camera().pose;
        const auto& cp = c.contact_point();
        const auto& d = c.direction();
        PushParams p = pushInWorld(T, Eigen::Vector3d(cp.x(), cp.y(), cp.z()), Eigen::Vector3d(d.x(), d.y(), d.z()));
        p.distance = c.distance();
        p.speed = c.speed();
        p.pusherRadius = pusherRadius_;
        p.settleLimit = settleLimit_;

        msg::PushResult r;
        r.command_seq(c.header().seq());
        r.header().frame_id("world");
        std::string invalid;
        if (!(p.distance > 0) || !(p.speed > 0) || !(p.direction.norm() > 1e-9) || !p.contact.allFinite())
            invalid = "distance and speed must be > 0, direction non-zero, contact finite";
        else if (p.distance > maxPushDistance_ || p.distance / p.speed > maxPushDuration_)
            invalid = fmt::format("at most {} m and {} s per push", maxPushDistance_, maxPushDuration_);
        if (!invalid.empty()) {
            r.success(false);
            r.message("invalid push: " + invalid);
            log().warn("{}", r.message());
            resultOut_->publish(r);
            return;
        }
        const auto t0 = std::chrono::steady_clock::now();
        const PushOutcome o = world_->push(p);
        const double simulatedMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        for (const Pose& pose : o.handPoses) {
            msg::HandPose h;
            h.header().frame_id("world");
            h.palm().position().x(pose.position.x());
            h.palm().position().y(pose.position.y());
            h.palm().position().z(pose.position.z());
            h.palm().orientation().x(pose.orientation.x());
            h.palm().orientation().y(pose.orientation.y());
            h.palm().orientation().z(pose.orientation.z());
            h.palm().orientation().w(pose.orientation.w());
            handOut_->publish(h);
        }
        std::string touched;
        for (uint32_t id : o.touched)
            touched += (touched.empty() ? "" : ", ") + std::to_string(id);
        r.success(true);
        r.distance_moved(o.distanceMoved);
        r.message(o.touched.empty() ? std::string("pushed, touched nothing")
                                    : fmt::format("pushed, touched object(s) {}; settled {} after {:.2f} s", touched,
                                                  o.settle.settled ? "yes" : "no", o.settle.time));
        const double renderMs = renderAndPublish();
        log().info("push of {:.3f} m: {} (physics {:.0f} ms, render {:.0f} ms)", o.distanceMoved, r.message(),
                   simulatedMs, renderMs);
        resultOut_->publish(r);
        ++pushes_;
        setMetric("pushes", std::to_string(pushes_));
    }

    std::optional<Output<msg::PointCloud>> cloudOut_;
    std::optional<Output<msg::LabeledPointCloud>> truthOut_;
    std::optional<Output<msg::HandPose>> handOut_;
    std::optional<Output<msg::PushResult>> resultOut_;
    std::unique_ptr<World> world_;
    std::optional<Renderer> renderer_;
    RenderedCloud frame_;
    msg::PointCloud cloud_;
    msg::LabeledPointCloud truth_;
    double pusherRadius_ = 0.01;
    double settleLimit_ = 5.0;
    static constexpr double maxPushDistance_ = 1.0;  // m
    static constexpr double maxPushDuration_ = 60.0; // s
    int readers_ = 0;                                // matched readers of cloud + ground_truth when last published
    int64_t pushes_ = 0;
};

} // namespace smx::simulator

SMX_REGISTER_COMPONENT(smx::simulator::TabletopSimulatorComponent, "TabletopSimulator")
