#include "table_top.h"

#include <fmt/format.h>

#include <chrono>

namespace smx::simulator {

const ParamBindings<TableTop::Settings>& TableTop::bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("scene", &Settings::scene).description("scene file, or 'random' for a seeded random scene");
        b.bind("seed", &Settings::seed).range(0, 1e15).description("seed of the noise and of the random scene");
        b.bind("random_objects", &Settings::randomObjects)
            .range(1, 20)
            .description("objects in a random scene (scene: random)");
        b.bind<double>("pusher_radius", [](Settings& s) -> double& { return s.push.pusherRadius; })
            .unit("m")
            .range(0.001, 0.1)
            .description("radius of the pusher sphere");
        b.bind<double>("settle_time_limit", [](Settings& s) -> double& { return s.push.settleLimit; })
            .unit("s")
            .range(0.01, 60)
            .description("simulated time to wait for the world to come to rest");
    });
}

void TableTop::describe(ManifestBuilder& m)
{
    m.input<msg::PushCommand>("push").optional().description(
        "pushes to execute (contact point, direction, distance, speed)");
    m.output<msg::HandPose>("hand").description("pusher (palm) poses along a push, world frame");
    m.output<msg::PushResult>("push_result").description("outcome of each push, after the world settled");
}

Scene TableTop::makeScene(const Settings& s)
{
    if (s.scene != "random") return loadScene(s.scene);
    RandomSceneOptions ro;
    ro.minObjects = ro.maxObjects = s.randomObjects;
    return randomScene(s.seed, ro);
}

TableTop::TableTop(PartHost& host, World& world, const Settings& s, HeadCamera& camera, SceneGraphPublisher& graphs)
    : host_(host), world_(world), s_(s), camera_(camera), graphs_(graphs), handOut_(host.output<msg::HandPose>("hand")),
      resultOut_(host.output<msg::PushResult>("push_result"))
{
    host_.input<msg::PushCommand>("push").onMessage([this](const msg::PushCommand& c) { onPush(c); });
}

void TableTop::onPush(const msg::PushCommand& c)
{
    // A verifier sends a push again, same stamp, to a reader that matched before its result came (it
    // may have been this one, late): one already executed is not executed twice.
    if (c.header().stamp_ns() != 0 && c.header().stamp_ns() == lastPushStamp_ && c.header().source() == lastPushSource_) {
        host_.log().info("push of stamp {} from {} again (sent to a newly matched reader): executed already, ignored",
                         c.header().stamp_ns(), c.header().source());
        return;
    }
    lastPushStamp_ = c.header().stamp_ns();
    lastPushSource_ = c.header().source();
    const bool world = c.header().frame_id() == "world" || c.header().frame_id() == "table";
    const Eigen::Isometry3d T = world ? Eigen::Isometry3d::Identity() : camera_.cloudPose();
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
        host_.log().warn("{}", r.message());
        resultOut_.publish(r);
        return;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const ContactPairs before = world_.contacts();
    const PushOutcome o = world_.push(p);
    const double simulatedMs = msSince(t0);
    publishHandPoses(o);
    std::string touched;
    for (uint32_t id : o.touched)
        touched += (touched.empty() ? "" : ", ") + std::to_string(id);
    r.success(true);
    r.distance_moved(o.distanceMoved);
    r.message(o.touched.empty() ? std::string("pushed, touched nothing")
                                : fmt::format("pushed, touched object(s) {}; settled {} after {:.2f} s", touched,
                                              o.settle.settled ? "yes" : "no", o.settle.time));
    graphs_.publish(uint64_t(pushes_) + 1, before, o);
    const double renderMs = camera_.renderCloud();
    r.cloud_stamp_ns(camera_.cloudStamp()); // the cloud after this push
    host_.log().info("push of {:.3f} m: {} (physics {:.0f} ms, render {:.0f} ms)", o.distanceMoved, r.message(),
                     simulatedMs, renderMs);
    resultOut_.publish(r);
    ++pushes_;
    host_.setMetric("pushes", std::to_string(pushes_));
}

void TableTop::publishHandPoses(const PushOutcome& o)
{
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
        handOut_.publish(h);
    }
}

} // namespace smx::simulator
