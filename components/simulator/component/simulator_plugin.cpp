// TabletopSimulator: a Bullet world of objects on a table, rendered as an organized RGB-D cloud
// with ground-truth labels; pushes from PushCommand move a kinematic pusher through it; grasps from
// GraspCommand move the hand (hand.h) through it while a head camera with ego-motion films it.
// The plugin only adapts smx_simulator (no DDS there) to ports and properties.
#include <smx/component.h>
#include <smx/msg/types.h>
#include <smx/simulator/grasp.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/world.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace smx::simulator {

namespace {

// What the component's properties set: the camera, the sensor model, the ego-motion and the push
// parameters of smx_simulator (their defaults in renderer.h and world.h) and the plugin's own settings.
struct Settings
{
    std::string scene = "config/scenes/two_boxes.yaml"; // or "random"
    uint64_t seed = 0;                                  // of the noise, a random scene and the FK error
    int randomObjects = 6;                              // objects in a random scene
    Camera camera;                                      // image size and intrinsics (its pose: the two below)
    std::vector<double> cameraPosition{0, -0.7, 0.7};   // m, world frame
    std::vector<double> cameraLookAt{0, 0, 0};          // m, world frame
    NoiseOptions noise;                                 // noise and shading on or off (its seed: `seed`)
    double rateHz = 0;                                  // republishing the frame (0: on connect and after pushes)
    PushParams push;                                    // the pusher's radius and the settle time limit
    double imageRateHz = 15;                            // images per simulated second while something moves
    double realTimeFactor = 1;                          // simulated seconds per wall-clock second (at most)
    EgoMotion ego;                                      // the head camera's
    std::vector<double> armShoulder{0.45, -0.55, 0.35}; // m, world frame
    uint32_t localizedObject = 1;                       // 0: none
    double fkErrorPosition = 0.02;                      // m, σ per axis
    double fkErrorRotationDeg = 3.0;                    // σ per axis
    int renderThreads = 2;                              // 0: one per core
};

const ParamBindings<Settings>& bindings()
{
    static const ParamBindings<Settings> b = [] {
        ParamBindings<Settings> b;
        b.bind("scene", &Settings::scene).description("scene file, or 'random' for a seeded random scene");
        b.bind("seed", &Settings::seed).range(0, 1e15).description("seed of the noise and of the random scene");
        b.bind("random_objects", &Settings::randomObjects)
            .range(1, 20)
            .description("objects in a random scene (scene: random)");
        b.bind<int>("width", [](Settings& s) -> int& { return s.camera.width; })
            .unit("px")
            .range(1, 4096)
            .description("image width");
        b.bind<int>("height", [](Settings& s) -> int& { return s.camera.height; })
            .unit("px")
            .range(1, 4096)
            .description("image height");
        b.bind<double>("fx", [](Settings& s) -> double& { return s.camera.fx; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length x");
        b.bind<double>("fy", [](Settings& s) -> double& { return s.camera.fy; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length y");
        b.bind<double>("cx", [](Settings& s) -> double& { return s.camera.cx; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point x");
        b.bind<double>("cy", [](Settings& s) -> double& { return s.camera.cy; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point y");
        b.bind("camera_position", &Settings::cameraPosition).unit("m").description("camera position, world frame");
        b.bind("camera_look_at", &Settings::cameraLookAt)
            .unit("m")
            .description("point the optical axis goes through, world frame");
        b.bind<bool>("noise", [](Settings& s) -> bool& {
             return s.noise.enabled;
         }).description("Kinect-like depth noise and disparity quantization");
        b.bind<bool>("shading", [](Settings& s) -> bool& {
             return s.noise.shading;
         }).description("shade colours by a light from above (off: the scene's flat colours)");
        b.bind("rate_hz", &Settings::rateHz)
            .unit("Hz")
            .range(0, 100)
            .description("republish the current frame at this rate (0: only on connect and after pushes)");
        b.bind<double>("pusher_radius", [](Settings& s) -> double& { return s.push.pusherRadius; })
            .unit("m")
            .range(0.001, 0.1)
            .description("radius of the pusher sphere");
        b.bind("image_rate_hz", &Settings::imageRateHz)
            .unit("Hz")
            .range(1, 120)
            .description("images per simulated second while a grasp or an object motion runs");
        b.bind("real_time_factor", &Settings::realTimeFactor)
            .range(0.01, 100)
            .description("simulated seconds per wall-clock second while a grasp or object motion runs (at most: "
                         "a frame takes as long as it takes to render)");
        b.bind<double>("ego_motion_deg", [](Settings& s) -> double& { return s.ego.amplitudeDeg; })
            .unit("deg")
            .range(0, 10)
            .description("head camera ego-motion: amplitude of pan (tilt 0.6 of it)");
        b.bind<double>("ego_motion_mm", [](Settings& s) -> double& { return s.ego.amplitudeMm; })
            .unit("mm")
            .range(0, 100)
            .description("head camera ego-motion: translation");
        b.bind<double>("ego_motion_hz", [](Settings& s) -> double& { return s.ego.frequencyHz; })
            .unit("Hz")
            .range(0, 10)
            .description("head camera ego-motion: frequency");
        b.bind("arm_shoulder", &Settings::armShoulder)
            .unit("m")
            .description("where the rendered upper arm ends, world frame (out of view)");
        b.bind("localized_object", &Settings::localizedObject)
            .range(0, 65533)
            .description("the object whose pose object and object_camera report (0: none)");
        b.bind("fk_error_position", &Settings::fkErrorPosition)
            .unit("m")
            .range(0, 0.5)
            .description("hand_fk: standard deviation of the forward kinematics' position error, per axis");
        b.bind("fk_error_rotation_deg", &Settings::fkErrorRotationDeg)
            .unit("deg")
            .range(0, 90)
            .description("hand_fk: standard deviation of its rotation error, per axis");
        b.bind("render_threads", &Settings::renderThreads)
            .range(0, 64)
            .description("ray casting threads (0: one per core)");
        b.bind<double>("settle_time_limit", [](Settings& s) -> double& { return s.push.settleLimit; })
            .unit("s")
            .range(0.01, 60)
            .description("simulated time to wait for the world to come to rest");
        return b;
    }();
    return b;
}

} // namespace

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
        m.output<msg::SceneGraph>("scene_graph")
            .qos("smx_writer_deep")
            .description("ground-truth scene graphs of each push (SEC section 3.3): the objects and the pusher, the "
                         "pairs in contact (Bullet), at rest before, along the push, at rest after (last); one "
                         "recording per push");
        m.input<msg::GraspCommand>("grasp").optional().description(
            "grasps to execute: straight lines from the hand's pose to pregrasp, then to grasp, at speed (m/s); "
            "speed 0 stops the hand; a new command replaces the running one");
        m.input<msg::ObjectMotionCommand>("object_motion")
            .optional()
            .description("moves an object kinematically by a displacement (world frame) over a duration");
        m.output<msg::Image>("image").description(
            "head camera colour image (rgb8), per frame while a grasp or an object motion runs, and on connect");
        m.output<msg::HandPose>("hand_camera")
            .description("hand (palm pose, fingertips) in the current head camera frame, per image frame");
        m.output<msg::HandPose>("hand_fk").description(
            "the hand as the robot's forward kinematics gives it, in the head camera frame: the true pose with a "
            "systematic error drawn per grasp command (the HandTracker's initial guess, III-A)");
        m.output<msg::ObjectPose>("object").description(
            "the localized object (world frame), per image frame: the visual servoing's object localization "
            "(Fig. 3), from the ground truth");
        m.output<msg::ObjectPose>("object_camera").description("the same object in the head camera frame");
        m.output<msg::GraspOutcome>("grasp_outcome")
            .description("one per GraspCommand: success when the grasp pose is reached with an object between "
                         "thumb and fingers");
        bindings().declare(m);
    }

    void onInit() override
    {
        cloudOut_.emplace(output<msg::PointCloud>("cloud"));
        truthOut_.emplace(output<msg::LabeledPointCloud>("ground_truth"));
        handOut_.emplace(output<msg::HandPose>("hand"));
        resultOut_.emplace(output<msg::PushResult>("push_result"));
        graphOut_.emplace(output<msg::SceneGraph>("scene_graph"));
        imageOut_.emplace(output<msg::Image>("image"));
        handCameraOut_.emplace(output<msg::HandPose>("hand_camera"));
        outcomeOut_.emplace(output<msg::GraspOutcome>("grasp_outcome"));
        handFkOut_.emplace(output<msg::HandPose>("hand_fk"));
        objectOut_.emplace(output<msg::ObjectPose>("object"));
        objectCameraOut_.emplace(output<msg::ObjectPose>("object_camera"));

        applyProperties(bindings(), s_);
        Scene scene;
        if (s_.scene == "random") {
            RandomSceneOptions ro;
            ro.minObjects = ro.maxObjects = s_.randomObjects;
            scene = randomScene(s_.seed, ro);
        } else {
            scene = loadScene(s_.scene); // SceneError names file, line and key: the component fails with it
        }
        world_ = std::make_unique<World>(scene);
        if (s_.localizedObject != 0) {
            try {
                localizedBounds_ = objectBounds(scene, s_.localizedObject);
            } catch (const std::out_of_range&) {
                throw std::invalid_argument(fmt::format("property localized_object: scene '{}' has no object {}",
                                                        scene.name, s_.localizedObject));
            }
        }
        fkRng_.seed(s_.seed + 1);
        drawFkError();
        const SettleResult s = world_->settle(s_.push.settleLimit);

        Camera cam = s_.camera;
        cam.pose =
            Camera::lookAt(point(s_.cameraPosition, "camera_position"), point(s_.cameraLookAt, "camera_look_at"));
        NoiseOptions noise = s_.noise;
        noise.seed = s_.seed;
        renderer_.emplace(cam, noise);
        renderer_->setThreads(s_.renderThreads);
        head_.emplace(cam, noise);
        head_->setThreads(s_.renderThreads);
        headBase_ = cam.pose;
        head_->setPose(s_.ego.pose(headBase_, world_->time()));
        world_->setHandGeometry(HandGeometry{}, point(s_.armShoulder, "arm_shoulder"));
        runner_.emplace(*world_);
        framePeriod_ = 1.0 / s_.imageRateHz;
        log().info("scene '{}': {} objects, settled {} after {:.2f} s simulated", scene.name, scene.objects.size(),
                   s.settled ? "yes" : "no", s.time);
        setMetric("scene", scene.name);

        input<msg::PushCommand>("push").onMessage([this](const msg::PushCommand& c) { onPush(c); });
        input<msg::GraspCommand>("grasp").onMessage([this](const msg::GraspCommand& c) { onGrasp(c); });
        input<msg::ObjectMotionCommand>("object_motion").onMessage([this](const msg::ObjectMotionCommand& c) {
            onObjectMotion(c);
        });
        every(framePeriod_ / s_.realTimeFactor, [this] { onFrame(); });
        // Topics are volatile: a reader that matches later gets the current frame once it is seen.
        every(0.05, [this] {
            const int readers = cloudOut_->subscribers() + truthOut_->subscribers();
            if (readers > readers_) publishFrame();
            readers_ = readers;
            const int imageReaders = imageOut_->subscribers();
            if (imageReaders > imageReaders_ && !image_.data().empty()) imageOut_->publish(image_);
            imageReaders_ = imageReaders;
        });
        if (s_.rateHz > 0) every(1.0 / s_.rateHz, [this] { publishFrame(); });
    }

    void onConnect() override
    {
        if (frame_.xyz.empty()) renderAndPublish();
        if (image_.data().empty()) renderImageAndPublish();
    }

  private:
    static Eigen::Vector3d point(const std::vector<double>& v, const std::string& name)
    {
        if (v.size() != 3) throw std::invalid_argument("property " + name + ": expected 3 numbers [x, y, z]");
        return {v[0], v[1], v[2]};
    }

    // Returns the render time, ms.
    double renderAndPublish()
    {
        const auto t0 = std::chrono::steady_clock::now();
        frame_ = renderer_->render(*world_);  // moved, not copied
        // Stamped when rendered, before any copy: a consumer's now - stamp is the whole way from here.
        const int64_t stamp = msg::nowNs();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        setMetric("render_ms", fmt::format("{:.1f}", ms));
        setMetric("valid_points", std::to_string(frame_.valid()));
        if (!views_) fillMessages(stamp);
        publishFrame(stamp);
        return ms;
    }

    // The copying path ($SMX_CLOUD_VIEWS=off): the messages are filled once per rendered frame;
    // republishing only stamps and sends them (the port copies them into its shared samples).
    void fillMessages(int64_t stamp)
    {
        cloud_.header().frame_id("camera");
        cloud_.width(frame_.width);
        cloud_.height(frame_.height);
        cloud_.xyz() = frame_.xyz;
        cloud_.rgb() = frame_.rgb;
        countCloudCopy(cloudOut_->topic(), "simulator: render -> message", frame_.width * size_t{frame_.height}, stamp);
        truth_.header().frame_id("camera");
        truth_.width(frame_.width);
        truth_.height(frame_.height);
        truth_.xyz() = frame_.xyz;
        truth_.rgb() = frame_.rgb;
        truth_.labels() = frame_.labels;
        countCloudCopy(truthOut_->topic(), "simulator: render -> message", frame_.width * size_t{frame_.height}, stamp);
    }

    // The frame copied into a loaned sample of `out` (on the zero-copy path the writer's shared memory:
    // the one copy between the renderer and a reader's view) and published.
    template <class T> void publishLoan(Output<T>& out, int64_t stamp, bool labels)
    {
        CloudLoan loan = out.loan(frame_.width, frame_.height);
        const size_t n = loan.points();
        std::memcpy(loan.xyz(), frame_.xyz.data(), 3 * n * sizeof(float));
        std::memcpy(loan.rgb(), frame_.rgb.data(), 3 * n);
        if (labels) std::memcpy(loan.labels(), frame_.labels.data(), n * sizeof(uint32_t));
        countCloudCopy(out.topic(), "simulator: render -> loan", n, stamp);
        loan.frameId = "camera";
        loan.stampNs = stamp;
        if (!out.publish(loan)) log().warn("could not publish the frame on {}", out.topic());
    }

    // `stamp` 0: now (a republished frame).
    void publishFrame(int64_t stamp = 0)
    {
        if (frame_.xyz.empty()) return;
        // One stamp for the cloud and its ground truth: consumers pair the two by it.
        if (stamp == 0) stamp = msg::nowNs();
        stamp_ = stamp;
        // Counted before: a reader matched while these go out is sent the frame again by the timer.
        readers_ = cloudOut_->subscribers() + truthOut_->subscribers();
        if (views_) {
            publishLoan(*cloudOut_, stamp, false);
            publishLoan(*truthOut_, stamp, true);
            return;
        }
        cloud_.header().stamp_ns(stamp);
        truth_.header().stamp_ns(stamp);
        cloudOut_->publish(cloud_);
        truthOut_->publish(truth_);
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
        p.pusherRadius = s_.push.pusherRadius;
        p.settleLimit = s_.push.settleLimit;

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
        const ContactPairs before = world_->contacts();
        const PushOutcome o = world_->push(p);
        const double simulatedMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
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
        publishSceneGraphs(before, o);
        const double renderMs = renderAndPublish();
        r.cloud_stamp_ns(stamp_);  // the cloud after this push
        log().info("push of {:.3f} m: {} (physics {:.0f} ms, render {:.0f} ms)", o.distanceMoved, r.message(),
                   simulatedMs, renderMs);
        resultOut_->publish(r);
        ++pushes_;
        setMetric("pushes", std::to_string(pushes_));
    }

    // The push as one SEC recording of ground-truth scene graphs: every object present throughout, the
    // pusher while it moves; at rest before (frame 0), one graph per hand pose, at rest after (last).
    void publishSceneGraphs(const ContactPairs& before, const PushOutcome& o)
    {
        std::vector<uint32_t> objects;
        for (const auto& [id, pose] : world_->poses())
            objects.push_back(id);
        uint64_t frame = 0;
        const auto send = [&](const ContactPairs& touching, bool pusher, bool last) {
            msg::SceneGraph g;
            g.header().frame_id("world");
            g.recording(uint64_t(pushes_) + 1);
            g.frame(frame++);
            std::vector<uint32_t> segments = objects;
            if (pusher) segments.push_back(kPusherLabel);
            std::sort(segments.begin(), segments.end());
            g.segments(segments);
            for (const auto& [a, b] : touching) {
                g.touch_a().push_back(a);
                g.touch_b().push_back(b);
            }
            g.last(last);
            graphOut_->publish(g);
        };
        send(before, false, false);
        for (const ContactPairs& c : o.contacts)
            send(c, true, false);
        send(world_->contacts(), false, true);
    }

    static Pose fromMsg(const msg::Pose& p)
    {
        Pose out;
        out.position = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
        out.orientation =
            Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
        return out;
    }

    static void toMsg(const Eigen::Isometry3d& T, msg::Pose& out)
    {
        const Eigen::Quaterniond q(T.rotation());
        out.position().x(T.translation().x());
        out.position().y(T.translation().y());
        out.position().z(T.translation().z());
        out.orientation().x(q.x());
        out.orientation().y(q.y());
        out.orientation().z(q.z());
        out.orientation().w(q.w());
    }

    // The hand in a frame whose pose in the world is `frame`: palm pose and fingertips.
    // `error` (hand frame) is applied to the palm pose first: forward kinematics with its error.
    msg::HandPose handIn(const Eigen::Isometry3d& frame, const std::string& frameId,
                         const Eigen::Isometry3d& error = Eigen::Isometry3d::Identity()) const
    {
        msg::HandPose h;
        h.header().frame_id(frameId);
        const Eigen::Isometry3d palm = frame.inverse() * world_->handPose().isometry() * error;
        toMsg(palm, h.palm());
        for (const Eigen::Vector3d& t : world_->handGeometry().fingertips(palm)) {
            msg::Vector3 v;
            v.x(t.x());
            v.y(t.y());
            v.z(t.z());
            h.fingertips().push_back(v);
        }
        return h;
    }

    // A new systematic forward kinematics error (per grasp command): Gaussian per axis.
    void drawFkError()
    {
        fkError_ = forwardKinematicsError(fkRng_, s_.fkErrorPosition, s_.fkErrorRotationDeg * M_PI / 180.0);
    }

    void publishObject(int64_t stamp)
    {
        if (s_.localizedObject == 0) return;
        auto fill = [&](const Eigen::Isometry3d& frame, const std::string& id, msg::ObjectPose& o) {
            o.header().frame_id(id);
            o.object_id(s_.localizedObject);
            const Eigen::Isometry3d T = frame.inverse() * world_->pose(s_.localizedObject).isometry();
            toMsg(T, o.placement());
            const Eigen::Vector3d c = T * localizedBounds_.centre;
            o.centre().x(c.x()), o.centre().y(c.y()), o.centre().z(c.z());
            o.extent().x(localizedBounds_.extent.x());
            o.extent().y(localizedBounds_.extent.y());
            o.extent().z(localizedBounds_.extent.z());
        };
        msg::ObjectPose world, camera;
        fill(Eigen::Isometry3d::Identity(), "world", world);
        fill(head_->camera().pose, "camera", camera);
        world.header().stamp_ns(stamp);
        camera.header().stamp_ns(stamp);
        objectOut_->publish(world);
        objectCameraOut_->publish(camera);
    }

    // Renders the head camera's image at the current ego-motion pose; returns the render time, ms.
    // Stamped `stamp` (0: now) with the hand and object poses of the frame.
    double renderImageAndPublish(int64_t stamp = 0)
    {
        const auto t0 = std::chrono::steady_clock::now();
        head_->setPose(s_.ego.pose(headBase_, world_->time()));
        const RenderedImage img = head_->renderImage(world_->shapes());
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        // One stamp for the image, the hand poses and the object poses of a frame: consumers pair them by it.
        if (stamp == 0) stamp = msg::nowNs();
        image_.header().frame_id("camera");
        image_.header().stamp_ns(stamp);
        image_.width(img.width);
        image_.height(img.height);
        image_.encoding("rgb8");
        image_.step(3 * img.width);
        image_.data() = img.rgb;
        imageOut_->publish(image_);
        imageReaders_ = imageOut_->subscribers();
        if (world_->hasHand()) {
            msg::HandPose world = handIn(Eigen::Isometry3d::Identity(), "world");
            msg::HandPose camera = handIn(head_->camera().pose, "camera");
            msg::HandPose fk = handIn(head_->camera().pose, "camera", fkError_);
            for (msg::HandPose* h : {&world, &camera, &fk})
                h->header().stamp_ns(stamp);
            handOut_->publish(world);
            handCameraOut_->publish(camera);
            handFkOut_->publish(fk);
        }
        publishObject(stamp);
        setMetric("image_ms", fmt::format("{:.1f}", ms));
        return ms;
    }

    // One image frame while something moves: physics for a frame period, the image, the hand; once
    // nothing is moving any more and the world is at rest, a new cloud.
    void onFrame()
    {
        if (!busy_) return;
        const auto t0 = std::chrono::steady_clock::now();
        // A motion that ended in this frame is stamped as the frame's image and hand: the hand where it ended.
        const int64_t stamp = msg::nowNs();
        for (const GraspReport& r : runner_->advance(framePeriod_))
            publishOutcome(r, stamp);
        const double physicsMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        const double imageMs = renderImageAndPublish(stamp);
        ++frames_;
        physicsMs_ += physicsMs;
        imageMs_ += imageMs;
        if (runner_->active()) {
            restFrames_ = 0;
            idleSince_ = world_->time();
            return;
        }
        restFrames_ = world_->atRest() ? restFrames_ + 1 : 0;
        const bool settled = restFrames_ * framePeriod_ >= world_->options().settleHold - 1e-9;
        if (settled || world_->time() - idleSince_ > s_.push.settleLimit) {
            busy_ = false;
            const double ms = renderAndPublish();
            log().info("motion done after {} frames: settled {}; per frame physics {:.1f} ms, image {:.1f} ms "
                       "(cloud rendered in {:.0f} ms)",
                       frames_, settled ? "yes" : "no", physicsMs_ / frames_, imageMs_ / frames_, ms);
            frames_ = 0;
            physicsMs_ = imageMs_ = 0;
        }
    }

    void publishOutcome(const GraspReport& r, int64_t stamp = 0)
    {
        msg::GraspOutcome o;
        o.header().frame_id("world");
        o.header().stamp_ns(stamp); // 0: stamped at publish
        o.command_seq(r.seq);
        o.success(r.success);
        o.reached(r.reached);
        o.collisions(0); // the simulator does not judge collisions: the executor counts its own
        o.corrections(0);
        o.message(r.message);
        outcomeOut_->publish(o);
        log().info("grasp {}: {}", r.seq, r.message);
        ++grasps_;
        setMetric("grasps", std::to_string(grasps_));
    }

    // Poses in header.frame_id: "world", "table" or empty: world frame; "camera": the head camera's
    // current frame (that of hand_camera and image).
    void onGrasp(const msg::GraspCommand& c)
    {
        const std::string& frame = c.header().frame_id();
        GraspRequest req;
        req.seq = c.header().seq();
        req.speed = c.speed();
        req.pregrasp = fromMsg(c.pregrasp());
        req.grasp = fromMsg(c.grasp());
        std::string invalid;
        if (frame == "camera") {
            const Eigen::Isometry3d T = head_->camera().pose;
            req.pregrasp = Pose::fromIsometry(T * req.pregrasp.isometry());
            req.grasp = Pose::fromIsometry(T * req.grasp.isometry());
        } else if (!frame.empty() && frame != "world" && frame != "table") {
            invalid = "unknown frame '" + frame + "' (world, table or camera)";
        }
        auto finite = [](const Pose& p) {
            return p.position.allFinite() && p.orientation.coeffs().allFinite() && p.orientation.norm() > 1e-6;
        };
        if (!finite(req.pregrasp) || !finite(req.grasp) || !std::isfinite(req.speed))
            invalid = "poses and speed must be finite, orientations non-zero";
        else if (req.speed > maxGraspSpeed_)
            invalid = fmt::format("speed at most {} m/s", maxGraspSpeed_);
        if (!invalid.empty()) {
            GraspReport r;
            r.seq = req.seq;
            r.message = "invalid grasp: " + invalid;
            log().warn("{}", r.message);
            publishOutcome(r);
            return;
        }
        drawFkError();
        for (const GraspReport& r : runner_->start(req))
            publishOutcome(r);
        busy_ = true;
        idleSince_ = world_->time();
    }

    void onObjectMotion(const msg::ObjectMotionCommand& c)
    {
        ObjectMotion m;
        m.object = c.object_id();
        m.displacement = Eigen::Vector3d(c.displacement().x(), c.displacement().y(), c.displacement().z());
        m.duration = c.duration();
        if (!m.displacement.allFinite() || !std::isfinite(m.duration) || m.displacement.norm() > 1.0 ||
            m.duration > maxPushDuration_) {
            log().warn("invalid object motion of object {}: at most 1 m over at most {} s", m.object, maxPushDuration_);
            return;
        }
        try {
            runner_->moveObject(m);
        } catch (const std::out_of_range&) {
            log().warn("object motion: no object with id {}", m.object);
            return;
        }
        log().info("moving object {} by ({:.4f}, {:.4f}, {:.4f}) m over {:.2f} s", m.object, m.displacement.x(),
                   m.displacement.y(), m.displacement.z(), m.duration);
        busy_ = true;
        idleSince_ = world_->time();
    }

    std::optional<Output<msg::PointCloud>> cloudOut_;
    std::optional<Output<msg::LabeledPointCloud>> truthOut_;
    std::optional<Output<msg::HandPose>> handOut_;
    std::optional<Output<msg::PushResult>> resultOut_;
    std::optional<Output<msg::SceneGraph>> graphOut_;
    std::optional<Output<msg::Image>> imageOut_;
    std::optional<Output<msg::HandPose>> handCameraOut_;
    std::optional<Output<msg::GraspOutcome>> outcomeOut_;
    std::optional<Output<msg::HandPose>> handFkOut_;
    std::optional<Output<msg::ObjectPose>> objectOut_, objectCameraOut_;
    Settings s_; // as the properties set it
    Bounds localizedBounds_;
    std::mt19937_64 fkRng_;
    Eigen::Isometry3d fkError_ = Eigen::Isometry3d::Identity(); // palm_fk = palm · fkError: about the palm, hand frame
    std::optional<Renderer> head_;                              // the head camera of the images (ego-motion)
    Eigen::Isometry3d headBase_ = Eigen::Isometry3d::Identity();
    std::optional<GraspRunner> runner_;
    msg::Image image_;
    double framePeriod_ = 1.0 / 15; // simulated s per image
    bool busy_ = false;             // a grasp or motion runs, or the world settles after one
    int restFrames_ = 0;
    double idleSince_ = 0; // simulated s when nothing was moved any more
    int64_t frames_ = 0, grasps_ = 0;
    double physicsMs_ = 0, imageMs_ = 0; // summed over the frames of the current motion
    int imageReaders_ = 0;
    static constexpr double maxGraspSpeed_ = 1.0; // m/s
    std::unique_ptr<World> world_;
    std::optional<Renderer> renderer_;
    RenderedCloud frame_;
    bool views_ = cloudViewsOn();  // frames sent from loans ($SMX_CLOUD_VIEWS), else from the messages below
    int64_t stamp_ = 0;            // of the frame published last
    msg::PointCloud cloud_;
    msg::LabeledPointCloud truth_;
    static constexpr double maxPushDistance_ = 1.0;  // m
    static constexpr double maxPushDuration_ = 60.0; // s
    int readers_ = 0;                                // matched readers of cloud + ground_truth when last published
    int64_t pushes_ = 0;
};

} // namespace smx::simulator

SMX_REGISTER_COMPONENT(smx::simulator::TabletopSimulatorComponent, "TabletopSimulator")
