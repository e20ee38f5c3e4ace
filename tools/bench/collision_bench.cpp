// smx_bench_collision: the visual collision detector's whole step (grey conversion, Farneback flow, texture
// and hand masks, ego-motion homography, x-means, decision; CollisionDetector::detect) on VGA frames, against
// plain cv::calcOpticalFlowFarneback on the full VGA grey images with OpenCV's sample parameters (0.5, 3,
// 15, 3, 5, 1.2), on the same frames in the same run, the two alternating. Frame pairs: the two real Kinect
// frames of data/pcl (when present) and three synthetic pairs (an object moving in front of the
// hand under ego-motion, ego-motion alone, a distractor far from the hand). Target: the step at >= 25 Hz.
// Reports; does not assert.
#include <smx/collision/collision_detector.h>
#include <smx/datasets/collision_scene.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using namespace smx::collision;
using namespace smx::datasets;

namespace {

using Clock = std::chrono::steady_clock;

struct FramePair
{
    std::string name;
    cv::Mat first, second;
    HandState hand0, hand1;
    bool expect_collision = false;
};

double quantile(std::vector<double> v, double q)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

std::vector<FramePair> framePairs(const std::string& dataDir)
{
    std::vector<FramePair> pairs;
    const std::string a = dataDir + "/pcl/frame_20121214T142255.814212_rgb.tiff";
    const std::string b = dataDir + "/pcl/frame_20121214T142256.068683_rgb.tiff";
    if (std::filesystem::exists(a) && std::filesystem::exists(b)) {
        // No hand in view: a hand pose at 0.8 m whose region covers the laptop and the box.
        pairs.push_back({"kinect pair (real)", cv::imread(a), cv::imread(b), syntheticHand({-0.1f, 0.0f, 0.8f}),
                         syntheticHand({-0.095f, 0.0f, 0.8f}), false});
    } else {
        std::cout << "WARN: the Kinect frames are not in " << dataDir << "/pcl: synthetic pairs only\n";
    }
    SyntheticSpec s;
    s.hand0 = syntheticHand({0.0f, 0.0f, 0.6f});
    s.hand1 = syntheticHand({0.005f, 0.0f, 0.6f});
    const Region r = regionInFront(s.hand1, Eigen::Vector3f::UnitX(), s.intrinsics, s.size, CollisionParams{});
    const cv::Rect object(cvRound(r.centre_px.x) - 40, cvRound(r.centre_px.y) - 40, 80, 80);
    const cv::Point2f ego(3, -2);
    SyntheticSpec hit = s;
    hit.patches.push_back({object, ego + cv::Point2f(2, -1), 11});
    SyntheticPair p = makeSyntheticPair(hit);
    pairs.push_back({"synthetic: object moved 2 px", p.first, p.second, s.hand0, s.hand1, true});
    p = makeSyntheticPair(s);
    pairs.push_back({"synthetic: ego-motion only", p.first, p.second, s.hand0, s.hand1, false});
    SyntheticSpec distractor = s;
    distractor.patches.push_back({cv::Rect(60, 340, 90, 90), ego + cv::Point2f(-3, 2), 21});
    p = makeSyntheticPair(distractor);
    pairs.push_back({"synthetic: distractor", p.first, p.second, s.hand0, s.hand1, false});
    return pairs;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_collision: the collision detection step on VGA against plain Farneback"};
    int samples = 60, threads = 0;
    float scale = CollisionParams{}.scale;
    std::string dataDir = SMX_DATA_DIR, pictures;
    app.add_option("--samples", samples, "timed steps per frame pair and method")->check(CLI::PositiveNumber);
    app.add_option("--threads", threads, "cv::setNumThreads (0: OpenCV's default, all cores)");
    app.add_option("--scale", scale, "the detector's processing scale")->check(CLI::Range(0.05, 1.0));
    app.add_option("--data", dataDir, "the shared data folder");
    app.add_option("--pictures", pictures, "write a Fig. 4 PNG per frame pair into this folder");
    CLI11_PARSE(app, argc, argv);
    if (threads > 0) cv::setNumThreads(threads);

    CollisionParams params;
    params.scale = scale;
    const std::vector<FramePair> pairs = framePairs(dataDir);
    std::cout << fmt::format("smx_bench_collision: {} frame pairs at 640x480, {} samples each; detector at scale {} "
                             "({}x{}), Farneback baseline at full VGA; OpenCV {} threads, {} cores\n",
                             pairs.size(), samples, scale, cvRound(640 * scale), cvRound(480 * scale),
                             cv::getNumThreads(), cv::getNumberOfCPUs());
    std::cout << fmt::format("\n  {:<30} {:>9} {:>9} {:>8} | {:>9} {:>9} {:>8} | {:>6} | {}\n", "frames", "step med",
                             "p90", "Hz", "Farneb.", "p90", "Hz", "ratio", "result");
    bool allFast = true, allRight = true;
    std::vector<double> everyStep;
    for (const FramePair& fp : pairs) {
        cv::Mat g0, g1, flow;
        cv::cvtColor(fp.first, g0, cv::COLOR_BGR2GRAY);
        cv::cvtColor(fp.second, g1, cv::COLOR_BGR2GRAY);
        CollisionDetector d(params);
        std::vector<double> step, stepFlow, stepCluster, base;
        CollisionResult r;
        for (int i = -3; i < samples; ++i) { // 3 warm-up rounds
            d.reset();
            d.detect(fp.first, fp.hand0);
            const auto t0 = Clock::now();
            r = d.detect(fp.second, fp.hand1);
            const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            const auto t1 = Clock::now();
            cv::calcOpticalFlowFarneback(g0, g1, flow, 0.5, 3, 15, 3, 5, 1.2, 0);
            const double msBase = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
            if (i < 0) continue;
            step.push_back(ms);
            stepFlow.push_back(r.flow_ms);
            stepCluster.push_back(r.cluster_ms + r.decision_ms);
            base.push_back(msBase);
            everyStep.push_back(ms);
        }
        const double med = quantile(step, 0.5), medBase = quantile(base, 0.5);
        const bool right = r.collision == fp.expect_collision;
        allRight = allRight && right;
        allFast = allFast && 1000.0 / med >= 25.0;
        std::cout << fmt::format("  {:<30} {:>6.1f} ms {:>6.1f} ms {:>5.1f} Hz | {:>6.1f} ms {:>6.1f} ms {:>5.1f} Hz | "
                                 "{:>5.1f}x | {} (expected {}), k = {}; flow {:.1f} ms, rest {:.1f} ms\n",
                                 fp.name, med, quantile(step, 0.9), 1000.0 / med, medBase, quantile(base, 0.9),
                                 1000.0 / medBase, medBase / med, r.collision ? "collision" : "none",
                                 fp.expect_collision ? "collision" : "none", r.clusters, quantile(stepFlow, 0.5),
                                 quantile(stepCluster, 0.5));
        if (!pictures.empty()) {
            std::filesystem::create_directories(pictures);
            std::string file = fp.name;
            for (char& c : file)
                c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
            d.writeDebugPng(pictures + "/" + file + ".png");
        }
    }
    const double med = quantile(everyStep, 0.5), p90 = quantile(everyStep, 0.9);
    std::cout << "\nTargets\n";
    std::cout << fmt::format("detection step on VGA: median {:.1f} ms = {:.1f} Hz, p90 {:.1f} ms = {:.1f} Hz over all "
                             "pairs (target: every pair's median >= 25 Hz; the paper: 2-3 Hz) {}\n",
                             med, 1000.0 / med, p90, 1000.0 / p90, allFast ? "PASS" : "MISS");
    std::cout << fmt::format("decisions as expected on every pair: {}\n", allRight ? "PASS" : "MISS");
    return 0;
}
