#include "grasping.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::simulator {

const ParamBindings<Grasping::Settings>& Grasping::bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("image_rate_hz", &Settings::imageRateHz)
            .unit("Hz")
            .range(1, 120)
            .description("images per simulated second while a grasp or an object motion runs");
        b.bind("real_time_factor", &Settings::realTimeFactor)
            .range(0.01, 100)
            .description("simulated seconds per wall-clock second while a grasp or object motion runs (at most: "
                         "a frame takes as long as it takes to render)");
    });
}

void Grasping::describe(ManifestBuilder& m)
{
    m.input<msg::GraspCommand>("grasp").optional().description(
        "grasps to execute: straight lines from the hand's pose to pregrasp, then to grasp, at speed (m/s); "
        "speed 0 stops the hand; a new command replaces the running one");
    m.input<msg::ObjectMotionCommand>("object_motion")
        .optional()
        .description("moves an object kinematically by a displacement (world frame) over a duration");
    m.output<msg::GraspOutcome>("grasp_outcome")
        .description("one per GraspCommand: success when the grasp pose is reached with an object between "
                     "thumb and fingers");
}

Grasping::Grasping(PartHost& host, World& world, const Settings& s, double settleLimit, HeadCamera& camera,
                   HandAndObject& hand)
    : host_(host), world_(world), settleLimit_(settleLimit), camera_(camera), hand_(hand),
      outcomeOut_(host.output<msg::GraspOutcome>("grasp_outcome")), runner_(world), framePeriod_(1.0 / s.imageRateHz)
{
    host_.input<msg::GraspCommand>("grasp").onMessage([this](const msg::GraspCommand& c) { onGrasp(c); });
    host_.input<msg::ObjectMotionCommand>("object_motion").onMessage([this](const msg::ObjectMotionCommand& c) {
        onObjectMotion(c);
    });
    host_.every(framePeriod_ / s.realTimeFactor, [this] { onFrame(); });
}

double Grasping::imageFrame(int64_t stamp)
{
    const double ms = camera_.renderImage(stamp);
    hand_.publish(stamp);
    return ms;
}

// One image frame while something moves: physics for a frame period, the image, the hand; once
// nothing is moving any more and the world is at rest, a new cloud.
void Grasping::onFrame()
{
    if (!busy_) return;
    const auto t0 = std::chrono::steady_clock::now();
    // A motion that ended in this frame is stamped as the frame's image and hand: the hand where it ended.
    const int64_t stamp = msg::nowNs();
    for (const GraspReport& r : runner_.advance(framePeriod_))
        publishOutcome(r, stamp);
    const double physicsMs = msSince(t0);
    const double imageMs = imageFrame(stamp);
    ++frames_;
    physicsMs_ += physicsMs;
    imageMs_ += imageMs;
    if (runner_.active()) {
        restFrames_ = 0;
        idleSince_ = world_.time();
        return;
    }
    restFrames_ = world_.atRest() ? restFrames_ + 1 : 0;
    const bool settled = restFrames_ * framePeriod_ >= world_.options().settleHold - 1e-9;
    if (settled || world_.time() - idleSince_ > settleLimit_) {
        busy_ = false;
        const double ms = camera_.renderCloud();
        host_.log().info("motion done after {} frames: settled {}; per frame physics {:.1f} ms, image {:.1f} ms "
                         "(cloud rendered in {:.0f} ms)",
                         frames_, settled ? "yes" : "no", physicsMs_ / frames_, imageMs_ / frames_, ms);
        frames_ = 0;
        physicsMs_ = imageMs_ = 0;
    }
}

void Grasping::publishOutcome(const GraspReport& r, int64_t stamp)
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
    outcomeOut_.publish(o);
    host_.log().info("grasp {}: {}", r.seq, r.message);
    ++grasps_;
    host_.setMetric("grasps", std::to_string(grasps_));
}

void Grasping::started()
{
    busy_ = true;
    idleSince_ = world_.time();
}

namespace {

Pose fromMsg(const msg::Pose& p)
{
    Pose out;
    out.position = Eigen::Vector3d(p.position().x(), p.position().y(), p.position().z());
    out.orientation =
        Eigen::Quaterniond(p.orientation().w(), p.orientation().x(), p.orientation().y(), p.orientation().z());
    return out;
}

bool finite(const Pose& p)
{
    return p.position.allFinite() && p.orientation.coeffs().allFinite() && p.orientation.norm() > 1e-6;
}

} // namespace

void Grasping::onGrasp(const msg::GraspCommand& c)
{
    const std::string& frame = c.header().frame_id();
    GraspRequest req;
    req.seq = c.header().seq();
    req.speed = c.speed();
    req.pregrasp = fromMsg(c.pregrasp());
    req.grasp = fromMsg(c.grasp());
    std::string invalid;
    if (frame == "camera") {
        const Eigen::Isometry3d T = camera_.imagePose();
        req.pregrasp = Pose::fromIsometry(T * req.pregrasp.isometry());
        req.grasp = Pose::fromIsometry(T * req.grasp.isometry());
    } else if (!frame.empty() && frame != "world" && frame != "table") {
        invalid = "unknown frame '" + frame + "' (world, table or camera)";
    }
    if (!finite(req.pregrasp) || !finite(req.grasp) || !std::isfinite(req.speed))
        invalid = "poses and speed must be finite, orientations non-zero";
    else if (req.speed > maxGraspSpeed_)
        invalid = fmt::format("speed at most {} m/s", maxGraspSpeed_);
    if (!invalid.empty()) {
        GraspReport r;
        r.seq = req.seq;
        r.message = "invalid grasp: " + invalid;
        host_.log().warn("{}", r.message);
        publishOutcome(r);
        return;
    }
    hand_.drawFkError();
    for (const GraspReport& r : runner_.start(req))
        publishOutcome(r);
    started();
}

void Grasping::onObjectMotion(const msg::ObjectMotionCommand& c)
{
    ObjectMotion m;
    m.object = c.object_id();
    m.displacement = Eigen::Vector3d(c.displacement().x(), c.displacement().y(), c.displacement().z());
    m.duration = c.duration();
    if (!m.displacement.allFinite() || !std::isfinite(m.duration) || m.displacement.norm() > 1.0 ||
        m.duration > maxMotionDuration_) {
        host_.log().warn("invalid object motion of object {}: at most 1 m over at most {} s", m.object,
                         maxMotionDuration_);
        return;
    }
    try {
        runner_.moveObject(m);
    } catch (const std::out_of_range&) {
        host_.log().warn("object motion: no object with id {}", m.object);
        return;
    }
    host_.log().info("moving object {} by ({:.4f}, {:.4f}, {:.4f}) m over {:.2f} s", m.object, m.displacement.x(),
                     m.displacement.y(), m.displacement.z(), m.duration);
    started();
}

} // namespace smx::simulator
