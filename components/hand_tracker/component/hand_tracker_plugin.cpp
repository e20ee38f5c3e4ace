// HandTracker: the smx_hand_tracker particle filter behind ports and properties (no algorithm here).
#include <smx/component.h>

#include <smx/perception/opencv.h>
#include <smx/hand_tracker/hand_tracker.h>
#include <smx/msg/types.h>
#include <smx/pairing.h>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

namespace smx::hand_tracker {

namespace {

// What the component's properties set: the tracker's parameters (their defaults, with the paper's
// section, in hand_tracker.h) and the plugin's own pairing of images with their forward kinematics.
struct Settings
{
    HandTrackerParams tracker;
    double fkToleranceMs = 5.0; // an image takes the hand_fk nearest its stamp within ± this
    double fkWaitS = 3.0;       // an image whose hand_fk has not come after this long is skipped
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        using P = HandTrackerParams;
        // A member of the tracker's parameters.
        const auto tracker = [&b](const char* name, auto P::*member) {
            using M = std::remove_reference_t<decltype(std::declval<P&>().*member)>;
            return b.bind<M>(name, [member](Settings& s) -> M& { return s.tracker.*member; });
        };
        tracker("particles", &P::particles).range(1, 100000).description("particles (III-A: not given)");
        tracker("annealing_iterations", &P::annealing_iterations)
            .range(1, 20)
            .description("simulated annealing iterations per image (III-A: two)");
        tracker("annealing_beta", &P::annealing_beta)
            .range(0.01, 1)
            .description("iteration m of M rates with exp(β^(M-1-m)·Σω_j q_j)");
        tracker("annealing_noise", &P::annealing_noise)
            .range(0.01, 1)
            .description("iteration m adds noise scaled by this^m");
        tracker("sigma_position", &P::sigma_position).unit("m").range(0, 1).description("noise per axis per image");
        tracker("sigma_rotation_deg", &P::sigma_rotation_deg).unit("deg").range(0, 90).description("rotation noise");
        tracker("sigma_finger_deg", &P::sigma_finger_deg).unit("deg").range(0, 90).description("finger angle noise");
        tracker("interval_position", &P::interval_position)
            .unit("m")
            .range(0, 2)
            .description("particles within ± this of FK per camera axis (III-A)");
        tracker("interval_rotation_deg", &P::interval_rotation_deg)
            .unit("deg")
            .range(0, 180)
            .description("particles' rotation at most this far from FK's (III-A)");
        tracker("interval_finger_deg", &P::interval_finger_deg)
            .unit("deg")
            .range(0, 180)
            .description("finger angles within ± this of the measured ones (III-A)");
        const char* cue[5] = {"marker distance q1 = 1/d", "fingertip-coloured pixel count q2",
                              "fingertip-coloured fraction q3", "edges on the fingertip contours q4",
                              "edge directions along the contours q5"};
        for (size_t j = 0; j < 5; ++j)
            b.bind<double>(fmt::format("weight_{}", j + 1),
                           [j](Settings& s) -> double& { return s.tracker.weights[j]; })
                .range(0, 1000)
                .description(fmt::format("ω_{}: weight of the {} (III-A)", j + 1, cue[j]));
        tracker("marker_radius_weight", &P::marker_radius_weight)
            .range(0, 100)
            .description("q1's d also counts this times the marker's radius difference (px): the mono depth cue");
        tracker("tip_chromaticity", &P::tip_chromaticity)
            .range(0, 1)
            .description("fingertip colour: blue / (R+G+B) at least this");
        tracker("marker_chromaticity", &P::marker_chromaticity)
            .range(0, 1)
            .description("marker colour: red / (R+G+B) at least this");
        b.bind<double>("fx", [](Settings& s) -> double& { return s.tracker.intrinsics.fx; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length x of the image");
        b.bind<double>("fy", [](Settings& s) -> double& { return s.tracker.intrinsics.fy; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length y");
        b.bind<double>("cx", [](Settings& s) -> double& { return s.tracker.intrinsics.cx; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point x");
        b.bind<double>("cy", [](Settings& s) -> double& { return s.tracker.intrinsics.cy; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point y");
        b.bind("fk_tolerance_ms", &Settings::fkToleranceMs)
            .unit("ms")
            .range(0, 10000)
            .description(
                "an image takes the hand_fk nearest its stamp within ± this (the simulator stamps both alike)");
        b.bind("fk_wait_s", &Settings::fkWaitS)
            .unit("s")
            .range(0.01, 600)
            .description("an image whose hand_fk has not come after this long is skipped, logged");
        tracker("seed", &P::seed).range(0, 1e15).description("seed of the particle noise");
    });
}

} // namespace

class HandTrackerComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Hand tracking with a particle filter (Schiebener, Vahrenkamp, Asfour, III-A; deliverable "
                      "section 2.3): palm pose and 2 finger DoF, initialised from the red wrist marker and forward "
                      "kinematics, five cues (marker distance, fingertip colour count and fraction, edges, edge "
                      "directions) in the one head-camera image, two annealing iterations per image");
        m.input<msg::Image>("image").description("camera images, rgb8 or bgr8");
        m.input<msg::HandPose>("hand_fk").description(
            "the robot's forward kinematics of the hand in the camera frame (palm pose; fingertips unused, the "
            "finger configuration is taken as 0); each image takes the one of its stamp (within fk_tolerance_ms)");
        m.output<msg::HandPose>("hand").description(
            "the tracked hand in the camera frame (frame_id camera): palm pose and fingertips (thumb first), "
            "stamped with the image's stamp");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::HandPose>("hand"));
        Settings s;
        applyProperties(bindings(), s);
        const HandTrackerParams& p = s.tracker;
        tracker_.setParams(p);
        Inputs::Options o;
        o.tolerance = int64_t(s.fkToleranceMs * 1e6);
        o.timeout_s = s.fkWaitS;
        inputs_ = Inputs(o);
        log().info("hand tracking: {} particles, {} annealing iterations, interval ±{} m / {}° / {}°, weights ({}, {}, "
                   "{}, {}, {}), K = ({}, {}, {}, {})",
                   p.particles, p.annealing_iterations, p.interval_position, p.interval_rotation_deg,
                   p.interval_finger_deg, p.weights[0], p.weights[1], p.weights[2], p.weights[3], p.weights[4],
                   p.intrinsics.fx, p.intrinsics.fy, p.intrinsics.cx, p.intrinsics.cy);
        input<msg::HandPose>("hand_fk").onMessage([this](const msg::HandPose& h) { onFk(h); });
        input<msg::Image>("image").onMessage([this](const msg::Image& m) { onImage(m); });
        every(0.1, [this] { drain(); });
    }

  private:
    void onFk(const msg::HandPose& h)
    {
        if (h.header().frame_id() != "camera" && !warnedFrame_) {
            log().warn("hand_fk in frame '{}', expected 'camera': used as camera-frame poses", h.header().frame_id());
            warnedFrame_ = true;
        }
        const auto& q = h.palm().orientation();
        Eigen::Quaterniond rot(q.w(), q.x(), q.y(), q.z());
        if (rot.norm() < 1e-9) rot = Eigen::Quaterniond::Identity();
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = rot.normalized().toRotationMatrix();
        const auto& t = h.palm().position();
        T.translation() = Eigen::Vector3d(t.x(), t.y(), t.z());
        inputs_.addB(h.header().stamp_ns(), T);
        drain();
    }

    // Each image with the hand_fk of its stamp, in stamp order, whichever came first (never the latest).
    void onImage(const msg::Image& m)
    {
        inputs_.addA(m.header().stamp_ns(), m, steadySeconds());
        drain();
    }

    void drain()
    {
        for (Inputs::Result& r : inputs_.poll(steadySeconds())) {
            if (r.b) {
                process(r.a, *r.b);
                skipLogged_ = false;
                continue;
            }
            // One line when images start going without their FK; the rest are counted.
            setMetric("skipped_images", std::to_string(++skipped_));
            if (!skipLogged_)
                log().warn("image #{} (stamp {}) skipped: no hand_fk of its stamp on {} ({}); further ones counted in "
                           "the metric skipped_images",
                           r.a.header().seq(), r.key, input<msg::HandPose>("hand_fk").topic(), Inputs::explain(r));
            skipLogged_ = true;
        }
    }

    void process(const msg::Image& m, const Eigen::Isometry3d& fk)
    {
        cv::Mat image = perception::toMat(m);
        if (m.encoding() == "rgb8")
            cv::cvtColor(image, image, cv::COLOR_RGB2BGR);
        else if (m.encoding() != "bgr8")
            throw std::invalid_argument("image encoding '" + m.encoding() + "': rgb8 or bgr8 expected");
        const TrackedHand r = tracker_.track(image, fk);
        ++images_;
        publish(m, r);
        if (r.tracked != lastTracked_ || r.marker.found != lastMarker_)
            log().info("image #{}: {}{}", m.header().seq(), r.tracked ? "tracking" : "hand not in view (FK published)",
                       r.tracked && !r.marker.found ? ", marker not found" : "");
        lastTracked_ = r.tracked, lastMarker_ = r.marker.found;
        markers_ += r.marker.found;
        setMetric("images", std::to_string(images_));
        setMetric("last_ms", fmt::format("{:.1f}", r.ms));
        setMetric("marker_found", r.marker.found ? "true" : "false");
        setMetric("marker_rate", fmt::format("{:.2f}", double(markers_) / double(images_)));
        setMetric("tracked", r.tracked ? "true" : "false");
        setMetric("effective_particles", fmt::format("{:.0f}", r.effective_particles));
        const Eigen::Vector3d d = r.palm.translation() - fk.translation();
        setMetric("offset_from_fk_mm", fmt::format("{:.1f}", 1000 * d.norm()));
    }

    static msg::Vector3 vec(const Eigen::Vector3d& v)
    {
        msg::Vector3 o;
        o.x(v.x()), o.y(v.y()), o.z(v.z());
        return o;
    }

    void publish(const msg::Image& m, const TrackedHand& r)
    {
        message_.header().stamp_ns(m.header().stamp_ns());
        message_.header().frame_id("camera");
        msg::Pose pose;
        pose.position(vec(r.palm.translation()));
        const Eigen::Quaterniond q(r.palm.linear());
        msg::Quaternion mq;
        mq.x(q.x()), mq.y(q.y()), mq.z(q.z()), mq.w(q.w());
        pose.orientation(mq);
        message_.palm(pose);
        message_.fingertips().clear();
        for (const Eigen::Vector3d& t : r.fingertips)
            message_.fingertips().push_back(vec(t));
        out_->publish(message_);
    }

    std::optional<Output<msg::HandPose>> out_;
    HandTracker tracker_;
    using Inputs = Pairing<msg::Image, Eigen::Isometry3d>;
    Inputs inputs_; // images waiting for the hand_fk of their stamp, and the hand_fk poses
    uint64_t images_ = 0, markers_ = 0, skipped_ = 0;
    bool skipLogged_ = false;
    bool warnedFrame_ = false, lastTracked_ = false, lastMarker_ = false;
    msg::HandPose message_;
};

} // namespace smx::hand_tracker

SMX_REGISTER_COMPONENT(smx::hand_tracker::HandTrackerComponent, "HandTracker")
