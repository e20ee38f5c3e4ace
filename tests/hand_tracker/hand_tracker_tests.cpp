#include <smx/hand_tracker/hand_tracker.h>

#include <smx/simulator/hand.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <catch2/catch.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace smx::hand_tracker;
namespace sim = smx::simulator;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const Eigen::Vector3d kShoulder(0.45, -0.55, 0.35); // the simulator's default arm_shoulder

// A grasp scene with the hand on the approach of its successful grasp, seen by the head camera.
struct Sim
{
    sim::Scene scene;
    std::unique_ptr<sim::World> world;
    sim::Renderer head;
    Eigen::Isometry3d headBase = sim::Camera{}.pose;
    sim::EgoMotion ego;
    bool moveHead = false;
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity(); // world

    explicit Sim(const std::string& name, const sim::HandGeometry& hand = {})
        : scene(sim::loadScene(std::string(SMX_SOURCE_DIR) + "/config/scenes/grasping/" + name + ".yaml")),
          world(std::make_unique<sim::World>(scene))
    {
        world->settle(5.0);
        world->setHandGeometry(hand, kShoulder);
        head.setThreads(1);
        for (const sim::GraspSpec& g : scene.grasps)
            if (g.expectSuccess) {
                grasp = sim::graspPoses(scene, g).grasp.isometry();
                break;
            }
    }

    // The palm `back` metres behind the grasp pose along its approach.
    void placeHand(double back)
    {
        palm = grasp;
        palm.translation() -= back * grasp.linear().col(0);
        world->placeHand(sim::Pose::fromIsometry(palm));
        world->step(1);
    }

    Eigen::Isometry3d camera() const { return moveHead ? ego.pose(headBase, world->time()) : headBase; }
    Eigen::Isometry3d palmInCamera() const { return camera().inverse() * palm; }

    cv::Mat image()
    {
        head.setPose(camera());
        const sim::RenderedImage img = head.renderImage(world->shapes());
        cv::Mat rgb(int(img.height), int(img.width), CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
        cv::Mat bgr;
        cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
        return bgr;
    }
};

// The can scene with the hand 6 cm before its grasp: the image and the palm in the camera frame.
struct CanAtGrasp
{
    Sim s{"can"};
    cv::Mat image;
    Eigen::Isometry3d truth;
    CanAtGrasp()
    {
        s.placeHand(0.06);
        image = s.image();
        truth = s.palmInCamera();
    }
};

// A forward kinematics with a systematic error (`offset` in the camera frame, a rotation of `angleDeg` about
// the palm origin) and a little noise per call.
struct BiasedFk
{
    Eigen::Vector3d offset{0.0, 0.0, 0.0};
    double angleDeg = 0;
    Eigen::Vector3d axis = Eigen::Vector3d(0.3, 1.0, 0.2).normalized();
    double noisePosition = 0.001, noiseDeg = 0.3;
    std::mt19937 rng{7};

    Eigen::Isometry3d operator()(const Eigen::Isometry3d& truth)
    {
        std::normal_distribution<double> n(0.0, 1.0);
        Eigen::Isometry3d T = truth;
        T.translation() += offset + noisePosition * Eigen::Vector3d(n(rng), n(rng), n(rng));
        const Eigen::Vector3d w = noiseDeg * kDeg * Eigen::Vector3d(n(rng), n(rng), n(rng));
        T.linear() = (Eigen::AngleAxisd(angleDeg * kDeg, axis) * Eigen::AngleAxisd(w.norm(), w.normalized()))
                         .toRotationMatrix() *
                     truth.linear();
        return T;
    }
};

double meanTipError(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b)
{
    REQUIRE(a.size() == b.size());
    double s = 0;
    for (size_t i = 0; i < a.size(); ++i)
        s += (a[i] - b[i]).norm();
    return s / double(a.size());
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

HandParticle particleOf(const Eigen::Isometry3d& palm)
{
    HandParticle s;
    s.position = palm.translation();
    s.orientation = Eigen::Quaterniond(palm.linear());
    return s;
}

} // namespace

TEST_CASE("the red wrist marker is found and localised within 1 cm", "[hand_tracker]")
{
    for (const std::string name : {"can", "box", "cup"}) {
        Sim s(name);
        s.placeHand(0.06);
        const Eigen::Isometry3d truth = s.palmInCamera();
        HandTracker tracker;
        const TrackedHand r = tracker.track(s.image(), truth);
        INFO(name);
        REQUIRE(r.marker.found);
        const Eigen::Vector3d m = tracker.hand().markerCentre(truth);
        Eigen::Vector2d px = Eigen::Vector2d::Zero();
        REQUIRE(tracker.params().intrinsics.project(m, px));
        WARN(name << ": marker " << (r.marker.position - m).norm() * 1000 << " mm from the truth, centroid "
                  << (r.marker.centroid - px).norm() << " px, radius " << r.marker.radius_px << " px, "
                  << r.marker.area_px << " px area, at " << m.norm() << " m");
        CHECK((r.marker.centroid - px).norm() < 1.5);
        CHECK((r.marker.position - m).norm() < 0.01);
        CHECK(r.tracked);
        CHECK(r.initialized);
    }
}

TEST_CASE("from a biased forward kinematics the tracked fingertips are much closer to the truth", "[hand_tracker]")
{
    // The approach of the successful grasp at 5 cm/s, a frame every 0.1 s (20 frames, 10 cm), the head moving
    // a little; FK off by 3 cm and 5°.
    for (const std::string name : {"can", "box"}) {
        Sim s(name);
        s.moveHead = true;
        BiasedFk fk;
        fk.offset = 0.03 * Eigen::Vector3d(1.0, -0.6, 0.5).normalized();
        fk.angleDeg = 5;
        HandTracker tracker;
        std::vector<double> tracked, kinematics, ms;
        for (int k = 0; k < 20; ++k) {
            s.placeHand(0.12 - 0.005 * k);
            s.world->step(23); // 0.1 s per frame with the one step of placeHand
            const Eigen::Isometry3d truth = s.palmInCamera();
            const Eigen::Isometry3d f = fk(truth);
            const TrackedHand r = tracker.track(s.image(), f);
            const std::vector<Eigen::Vector3d> tips = tracker.hand().fingertips(truth);
            REQUIRE(r.tracked);
            tracked.push_back(meanTipError(r.fingertips, tips));
            kinematics.push_back(meanTipError(tracker.fingertips(f, {0, 0}), tips));
            ms.push_back(r.ms);
        }
        const double mt = median(tracked), mk = median(kinematics);
        WARN(name << ": median fingertip error tracked " << mt * 1000 << " mm, forward kinematics " << mk * 1000
                  << " mm (last frame " << tracked.back() * 1000 << " mm); " << median(ms) << " ms per image");
        CHECK(mt < 0.25 * mk);
        CHECK(mt < 0.008);
    }
}

TEST_CASE("without the marker in the image the fingertip cues still correct FK across the view", "[hand_tracker]")
{
    // The marker rendered in the palm's grey: never found; the particles start at FK's position. One image has
    // no depth without the marker (the fingertips are small): only the error across the viewing rays is
    // corrected, the depth drifts (README: limits).
    sim::HandGeometry hidden;
    hidden.markerColor = hidden.palmColor;
    Sim s("can", hidden);
    BiasedFk fk;
    fk.offset = 0.02 * Eigen::Vector3d(1.0, -1.0, 0.0).normalized(); // across the view
    fk.angleDeg = 3;
    HandTracker tracker;
    std::vector<double> tracked, kinematics, trackedLateral, kinematicsLateral;
    auto lateral = [](const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
        double sum = 0;
        for (size_t i = 0; i < b.size(); ++i) {
            const Eigen::Vector3d e = a[i] - b[i], ray = b[i].normalized();
            sum += (e - e.dot(ray) * ray).norm();
        }
        return sum / double(b.size());
    };
    for (int k = 0; k < 20; ++k) {
        s.placeHand(0.12 - 0.005 * k);
        s.world->step(23);
        const Eigen::Isometry3d truth = s.palmInCamera();
        const Eigen::Isometry3d f = fk(truth);
        const TrackedHand r = tracker.track(s.image(), f);
        REQUIRE(r.tracked);
        REQUIRE_FALSE(r.marker.found);
        const std::vector<Eigen::Vector3d> tips = tracker.hand().fingertips(truth),
                                           fkTips = tracker.fingertips(f, {0, 0});
        tracked.push_back(meanTipError(r.fingertips, tips));
        kinematics.push_back(meanTipError(fkTips, tips));
        trackedLateral.push_back(lateral(r.fingertips, tips));
        kinematicsLateral.push_back(lateral(fkTips, tips));
    }
    WARN("no marker: median fingertip error tracked "
         << median(tracked) * 1000 << " mm (last frame " << tracked.back() * 1000 << " mm), forward kinematics "
         << median(kinematics) * 1000 << " mm; across the view " << median(trackedLateral) * 1000 << " mm vs "
         << median(kinematicsLateral) * 1000 << " mm");
    CHECK(median(trackedLateral) < 0.5 * median(kinematicsLateral));
}

TEST_CASE("particles never leave the interval around forward kinematics", "[hand_tracker]")
{
    // FK 8 cm and 15° off: the image pulls the particles beyond the interval (here ±5 cm, 10°, ±20°).
    Sim s("can");
    HandTrackerParams p;
    p.interval_position = 0.05;
    p.interval_rotation_deg = 10;
    p.interval_finger_deg = 20;
    HandTracker tracker(p);
    BiasedFk fk;
    fk.offset = Eigen::Vector3d(0.08, 0.0, 0.0);
    fk.angleDeg = 15;
    for (int k = 0; k < 5; ++k) {
        s.placeHand(0.10 - 0.005 * k);
        const Eigen::Isometry3d f = fk(s.palmInCamera());
        const std::array<double, 2> fingers{0.1 + 0.05 * k, -0.2}; // the thumb closing
        tracker.track(s.image(), f, fingers);
        REQUIRE(tracker.particles().size() == size_t(p.particles));
        const Eigen::Quaterniond qf(f.linear());
        for (const HandParticle& q : tracker.particles()) {
            const Eigen::Vector3d d = q.position - f.translation();
            REQUIRE(d.cwiseAbs().maxCoeff() <= p.interval_position + 1e-9);
            REQUIRE(Eigen::AngleAxisd(q.orientation * qf.inverse()).angle() <= p.interval_rotation_deg * kDeg + 1e-6);
            REQUIRE(std::abs(q.fingers[0] - fingers[0]) <= p.interval_finger_deg * kDeg + 1e-9);
            REQUIRE(std::abs(q.fingers[1] - fingers[1]) <= p.interval_finger_deg * kDeg + 1e-9);
        }
    }
}

TEST_CASE("a hand out of view gives tracked = false and FK's pose, then tracking starts again", "[hand_tracker]")
{
    const CanAtGrasp can;
    const cv::Mat& image = can.image;
    const Eigen::Isometry3d& truth = can.truth;
    HandTracker tracker;
    REQUIRE(tracker.track(image, truth).tracked);

    Eigen::Isometry3d away = truth;
    away.translation() += Eigen::Vector3d(1.5, 0.0, 0.0); // far right of the image
    TrackedHand r = tracker.track(image, away);
    CHECK_FALSE(r.tracked);
    CHECK_FALSE(r.marker.found);
    CHECK(r.tips_in_view == 0);
    CHECK(r.palm.isApprox(away));
    CHECK(r.fingertips.size() == 4);

    Eigen::Isometry3d behind = truth;
    behind.translation().z() = -0.5; // behind the camera
    r = tracker.track(image, behind);
    CHECK_FALSE(r.tracked);

    r = tracker.track(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0, 0, 0)), truth); // in view, nothing seen
    CHECK_FALSE(r.marker.found);

    tracker.reset();
    r = tracker.track(image, truth);
    CHECK(r.tracked);
    CHECK(r.initialized);
    CHECK(r.marker.found);
}

TEST_CASE("the cues rate the true configuration above displaced ones", "[hand_tracker]")
{
    const CanAtGrasp can;
    const cv::Mat& image = can.image;
    const Eigen::Isometry3d& truth = can.truth;
    HandTracker tracker;
    const CueValues t = tracker.rate(image, particleOf(truth), truth);
    INFO("true: q = " << t.q[0] << " " << t.q[1] << " " << t.q[2] << " " << t.q[3] << " " << t.q[4]);
    CHECK(t.q[0] > 0.5);
    CHECK(t.q[2] > 0.8);

    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0.01, 0, 0), Eigen::Vector3d(0, 0.01, 0), Eigen::Vector3d(-0.007, 0.007, 0)}) {
        Eigen::Isometry3d moved = truth;
        moved.translation() += d;
        const CueValues c = tracker.rate(image, particleOf(moved), truth);
        INFO("moved " << d.transpose() << ": q = " << c.q[0] << " " << c.q[1] << " " << c.q[2] << " " << c.q[3] << " "
                      << c.q[4]);
        CHECK(c.exponent < t.exponent - 2);
        CHECK(c.q[0] < t.q[0]);
        CHECK(c.q[2] < t.q[2]);
    }
    // Rotated 8° about the palm origin: the marker and the fingertips move.
    Eigen::Isometry3d turned = truth;
    turned.linear() = Eigen::AngleAxisd(8 * kDeg, Eigen::Vector3d::UnitY()) * truth.linear();
    const CueValues c = tracker.rate(image, particleOf(turned), truth);
    CHECK(c.exponent < t.exponent - 2);
    // Fingers flexed 20°: only the fingertip cues see it.
    HandParticle flexed = particleOf(truth);
    flexed.fingers = {0.35, 0.35};
    const CueValues f = tracker.rate(image, flexed, truth);
    INFO("flexed: q = " << f.q[0] << " " << f.q[1] << " " << f.q[2] << " " << f.q[3] << " " << f.q[4]);
    CHECK(f.q[0] == Approx(t.q[0]));
    CHECK(f.exponent < t.exponent - 1);
}

TEST_CASE("the finger configuration: 0 is HandGeometry's straight fingers, flexion closes the hand", "[hand_tracker]")
{
    HandTracker tracker;
    const smx::perception::HandGeometry& g = tracker.hand();
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    palm.translation() = Eigen::Vector3d(0.1, 0.0, 0.8);
    const std::vector<Eigen::Vector3d> straight = tracker.fingertips(palm, {0, 0}), ref = g.fingertips(palm);
    REQUIRE(straight.size() == ref.size());
    for (size_t i = 0; i < ref.size(); ++i)
        CHECK((straight[i] - ref[i]).norm() < 1e-12);
    const std::vector<Eigen::Vector3d> flexed = tracker.fingertips(palm, {0.3, 0.3});
    const std::vector<Eigen::Vector3d> local = g.fingertips();
    for (size_t i = 0; i < ref.size(); ++i) {
        const Eigen::Vector3d p = palm.inverse() * flexed[i];
        CHECK(std::abs(p.y()) < std::abs(local[i].y()));                                    // towards the other side
        CHECK(Eigen::Vector2d(p.x(), p.y() - local[i].y()).norm() == Approx(local[i].x())); // about the root
    }
}
