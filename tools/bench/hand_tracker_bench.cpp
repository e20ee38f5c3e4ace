// smx_bench_hand_tracker: the HandTracker's accuracy and speed (issue 5, item 2; Schiebener, Vahrenkamp,
// Asfour, III-A) on approaches rendered by the simulator's library. Per grasp scene and trial: the palm moves
// along the scene's successful grasp approach at 5 cm/s, one VGA frame every 0.1 s, the head camera with its
// ego-motion; the forward kinematics is off by a systematic error (--offset in a random camera-frame
// direction, --angle about a random axis; per trial) plus a little noise per frame, or (--fk simulator) drawn
// as the TabletopSimulator's hand_fk draws it. Reports, per particle
// count: the median and 90th percentile of the mean fingertip error of the tracked hand and of FK's, its
// lateral (image-plane) and depth parts, the palm's, and HandTracker::track's time per image (the rendering
// excluded). Reports; does not assert.
#include <smx/hand_tracker/hand_tracker.h>

#include <smx/simulator/hand.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace sim = smx::simulator;
using namespace smx::hand_tracker;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const Eigen::Vector3d kShoulder(0.45, -0.55, 0.35); // the simulator's default arm_shoulder

double quantile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

struct Frame
{
    cv::Mat bgr;
    Eigen::Isometry3d truth, fk; // palm in the camera frame
};

// One approach: the frames with the truth and the biased FK.
// FK models: "palm" (the default): `offset` in a random direction and `angleDeg` about a random axis through the
// palm origin plus 1 mm / 0.3° noise per frame; "simulator": as the TabletopSimulator's hand_fk draws it,
// palm_fk = palm · E (E in the hand frame: about the palm), E drawn per approach with N(0, offset) per axis and
// a rotation vector N(0, angleDeg) per axis, no noise per frame.
std::vector<Frame> approach(const sim::Scene& scene, int frames, double offset, double angleDeg,
                            const std::string& model, bool hideMarker, std::mt19937& rng)
{
    sim::World world(scene);
    world.settle(5.0);
    sim::HandGeometry hand;
    if (hideMarker) hand.markerColor = hand.palmColor;
    world.setHandGeometry(hand, kShoulder);
    sim::Renderer head;
    head.setThreads(1);
    const Eigen::Isometry3d base = sim::Camera{}.pose;
    sim::EgoMotion ego;
    Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();
    for (const sim::GraspSpec& g : scene.grasps)
        if (g.expectSuccess) {
            grasp = sim::graspPoses(scene, g).grasp.isometry();
            break;
        }
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double phase = std::uniform_real_distribution<double>(0.0, 2.0)(rng);
    std::mt19937_64 fkRng(rng());
    const Eigen::Isometry3d E = sim::forwardKinematicsError(fkRng, offset, angleDeg * kDeg); // as hand_fk
    std::vector<Frame> out;
    for (int k = 0; k < frames; ++k) {
        Eigen::Isometry3d palm = grasp;
        palm.translation() -= (0.12 - 0.005 * k) * grasp.linear().col(0); // 5 cm/s at 10 Hz
        world.placeHand(sim::Pose::fromIsometry(palm));
        world.step(24);
        const Eigen::Isometry3d cam = ego.pose(base, world.time() + phase);
        head.setPose(cam);
        const sim::RenderedImage img = head.renderImage(world.shapes());
        Frame f;
        cv::Mat rgb(int(img.height), int(img.width), CV_8UC3, const_cast<uint8_t*>(img.rgb.data()));
        cv::cvtColor(rgb, f.bgr, cv::COLOR_RGB2BGR);
        f.truth = cam.inverse() * palm;
        if (model == "simulator") {
            f.fk = f.truth * E;
            out.push_back(std::move(f));
            continue;
        }
        f.fk = f.truth;
        f.fk.translation() += offset * dir + 0.001 * Eigen::Vector3d(n(rng), n(rng), n(rng));
        const Eigen::Vector3d w = 0.3 * kDeg * Eigen::Vector3d(n(rng), n(rng), n(rng));
        f.fk.linear() = (Eigen::AngleAxisd(angleDeg * kDeg, axis) * Eigen::AngleAxisd(w.norm(), w.normalized()))
                            .toRotationMatrix() *
                        f.truth.linear();
        out.push_back(std::move(f));
    }
    return out;
}

struct Errors
{
    std::vector<double> tips, lateral, depth, palm, ms, prepareMs;
    void add(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& truth,
             const Eigen::Vector3d& palmEst, const Eigen::Vector3d& palmTruth)
    {
        double t = 0, l = 0, d = 0;
        for (size_t i = 0; i < truth.size(); ++i) {
            const Eigen::Vector3d e = est[i] - truth[i], ray = truth[i].normalized();
            const double along = e.dot(ray);
            t += e.norm(), d += std::abs(along), l += (e - along * ray).norm();
        }
        const double n = double(truth.size());
        tips.push_back(t / n), lateral.push_back(l / n), depth.push_back(d / n);
        palm.push_back((palmEst - palmTruth).norm());
    }
};

std::string mm(const std::vector<double>& v)
{
    return fmt::format("{:5.1f} / {:5.1f}", 1000 * quantile(v, 0.5), 1000 * quantile(v, 0.9));
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"HandTracker accuracy against a biased forward kinematics, and its time per VGA image"};
    std::string scenes = std::string(SMX_SOURCE_DIR) + "/config/scenes/grasping";
    int trials = 3, frames = 20;
    double offset = 0.03, angle = 5;
    std::vector<int> particles{100, 200, 400, 800};
    HandTrackerParams base;
    std::vector<double> weights(base.weights.begin(), base.weights.end());
    app.add_option("--scenes", scenes, "a grasp scene file or a folder of them");
    app.add_option("--trials", trials, "approaches per scene (a random FK error direction each)");
    app.add_option("--frames", frames, "frames per approach (0.1 s, 5 mm each)");
    app.add_option("--offset", offset, "FK position error, m");
    app.add_option("--angle", angle, "FK rotation error, degrees");
    std::string model = "palm";
    app.add_option("--fk", model,
                   "FK error model: palm (fixed size, about the palm) or simulator (hand_fk's: "
                   "Gaussian with σ --offset and --angle per axis, about the palm)")
        ->check(CLI::IsMember({"palm", "simulator"}));
    app.add_option("--particles", particles, "particle counts to compare");
    app.add_option("--weights", weights, "ω_1..ω_5")->expected(5);
    app.add_option("--marker-radius-weight", base.marker_radius_weight, "q1: weight of the radius difference");
    app.add_option("--marker-min-distance", base.marker_min_distance_px, "q1: d at least this, px");
    app.add_option("--sigma-position", base.sigma_position, "m");
    app.add_option("--sigma-rotation", base.sigma_rotation_deg, "deg");
    app.add_option("--annealing", base.annealing_iterations, "annealing iterations per image");
    bool hideMarker = false;
    app.add_flag("--hide-marker", hideMarker, "render the wrist marker in the palm's colour (never found)");
    app.add_option("--depth-noise-without-marker", base.depth_noise_without_marker,
                   "position noise along the viewing ray without the marker, relative");
    int threads = 1;
    app.add_option("--threads", threads, "OpenCV threads (cv::setNumThreads; the tracker itself uses one)");
    CLI11_PARSE(app, argc, argv);
    cv::setNumThreads(threads);
    std::copy(weights.begin(), weights.end(), base.weights.begin());

    std::vector<std::string> files;
    if (std::filesystem::is_directory(scenes)) {
        for (const auto& e : std::filesystem::directory_iterator(scenes))
            if (e.path().extension() == ".yaml") files.push_back(e.path().string());
        std::sort(files.begin(), files.end());
    } else {
        files.push_back(scenes);
    }
    if (model == "palm")
        std::cout << fmt::format(
            "{} scenes x {} approaches x {} frames; FK off by {} cm and {} deg (random directions)\n", files.size(),
            trials, frames, offset * 100, angle);
    else
        std::cout << fmt::format("{} scenes x {} approaches x {} frames; FK as the simulator's hand_fk: σ {} cm and {} "
                                 "deg per axis, about the palm\n",
                                 files.size(), trials, frames, offset * 100, angle);
    std::vector<std::vector<Frame>> runs;
    std::mt19937 rng(11);
    for (const std::string& f : files) {
        const sim::Scene scene = sim::loadScene(f);
        for (int t = 0; t < trials; ++t)
            runs.push_back(approach(scene, frames, offset, angle, model, hideMarker, rng));
    }
    const sim::HandGeometry hand;
    Errors fkErr;
    for (const auto& run : runs)
        for (const Frame& f : run)
            fkErr.add(hand.fingertips(f.fk), hand.fingertips(f.truth), f.fk.translation(), f.truth.translation());
    std::cout << "                    fingertips     lateral        depth          palm           ms/image\n"
              << "                    median / p90 (mm)                                           median / p90\n";
    std::cout << fmt::format("forward kinematics  {}  {}  {}  {}\n", mm(fkErr.tips), mm(fkErr.lateral), mm(fkErr.depth),
                             mm(fkErr.palm));
    for (int n : particles) {
        HandTrackerParams p = base;
        p.particles = n;
        Errors e;
        int found = 0, total = 0;
        for (const auto& run : runs) {
            HandTracker tracker(p);
            for (const Frame& f : run) {
                const TrackedHand r = tracker.track(f.bgr, f.fk);
                e.add(r.fingertips, hand.fingertips(f.truth), r.palm.translation(), f.truth.translation());
                e.ms.push_back(r.ms);
                e.prepareMs.push_back(r.preprocess_ms);
                found += r.marker.found, ++total;
            }
        }
        std::cout << fmt::format(
            "tracker, {:4d} part.  {}  {}  {}  {}  {:5.2f} / {:5.2f} (prepare {:4.2f})  marker found {}/{}\n", n,
            mm(e.tips), mm(e.lateral), mm(e.depth), mm(e.palm), quantile(e.ms, 0.5), quantile(e.ms, 0.9),
            quantile(e.prepareMs, 0.5), found, total);
    }
    return 0;
}
