// smx_bench_segmentation (issue 10, build item 2): LccpSegmenter with PCL's supervoxels (the reference,
// Implementation::Pcl) against the organized implementation (Implementation::Organized), both with PCL's
// LCCP, P1 and the RANSAC ground-plane removal of the main scenario, on the same clouds in the same run,
// the two alternating: data/pcl/milk_cartoon_all_small_clorox.pcd (when present) and the
// simulated scenes of the main scenario (config/scenes/*.yaml rendered as smx eval push-verification
// renders them). Per cloud: median ms of the whole segment() call and of its supervoxels + LCCP part
// (the ground removal is the same code in both), speed-ups, the weighted overlap (appendix B, eq. 6)
// of the organized labels with PCL's, segment counts; then the segmentation measures against the
// simulator's ground truth for both. Targets: >= 2x faster, WOv >= 0.95. Reports; does not assert.
#include "bench_process.h"

#include <smx/evaluation/measures.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <pcl/io/pcd_io.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <glob.h>
#include <iostream>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace sim = smx::simulator;
namespace ev = smx::evaluation;
using smx::lccp::Implementation;
using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;
using Clock = std::chrono::steady_clock;

namespace {

using smx::bench::median;

struct Input
{
    std::string name;
    Cloud cloud;
    std::optional<ev::Labels> truth; // simulated scenes only
};

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v)
        s += x;
    return v.empty() ? 0 : s / double(v.size());
}

std::vector<std::string> globFiles(const std::string& pattern)
{
    std::vector<std::string> out;
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i)
            out.emplace_back(g.gl_pathv[i]);
    ::globfree(&g);
    std::sort(out.begin(), out.end());
    return out;
}

// As smx eval push-verification renders a run: settled world, camera at (0, -0.7, 0.7), Kinect-like noise.
Input renderScene(const std::string& file, uint64_t seed)
{
    const sim::Scene scene = sim::loadScene(file);
    sim::World world(scene);
    world.settle(5.0);
    const sim::RenderedCloud frame = sim::Renderer(sim::Camera(), sim::seededNoise(seed)).render(world);
    Input in;
    in.name = scene.name + " s" + std::to_string(seed);
    in.cloud = sim::toPcl(frame);
    in.truth = ev::withoutInvalidPoints(frame.labels, frame.xyz);
    return in;
}

struct Timed
{
    std::vector<double> total, svLccp, sv;
    LccpResult first;
};

void runOnce(const Cloud& cloud, const LccpParams& p, Timed& t)
{
    const auto t0 = Clock::now();
    LccpResult r = smx::lccp::LccpSegmenter(p).segment(cloud);
    t.total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t.svLccp.push_back(1000 * (r.seconds_supervoxels + r.seconds_lccp));
    t.sv.push_back(1000 * r.seconds_supervoxels);
    if (t.total.size() == 1) t.first = std::move(r);
}

struct Measures
{
    std::vector<double> wov, fp, fn, fos, fus, segs;
    void add(const ev::SegmentationScores& s)
    {
        wov.push_back(s.wov), fp.push_back(s.fp), fn.push_back(s.fn), fos.push_back(s.f_os), fus.push_back(s.f_us);
        segs.push_back(double(s.segment_count));
    }
};

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_segmentation: organized supervoxels + LCCP against PCL's, on the real cloud and the "
                 "simulated scenes"};
    int repeat = 11, seeds = 1;
    std::string dataDir = SMX_DATA_DIR, scenes = std::string(SMX_SOURCE_DIR) + "/config/scenes/*.yaml";
    app.add_option("--repeat", repeat, "timed runs per cloud and implementation (median)")->check(CLI::Range(1, 1000));
    app.add_option("--seeds", seeds, "noise seeds per simulated scene")->check(CLI::Range(1, 100));
    app.add_option("--scenes", scenes, "glob of scene files")->capture_default_str();
    app.add_option("--data", dataDir, "the shared data folder")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    std::vector<Input> inputs;
    const std::string pcd = dataDir + "/pcl/milk_cartoon_all_small_clorox.pcd";
    if (std::filesystem::exists(pcd)) {
        Input in;
        in.name = "milk_cartoon (real)";
        if (pcl::io::loadPCDFile(pcd, in.cloud) == 0) inputs.push_back(std::move(in));
    } else {
        std::cout << "WARN: " << pcd << " not found: simulated scenes only\n";
    }
    const std::vector<std::string> files = globFiles(scenes);
    if (files.empty()) std::cout << "WARN: no scene file matches " << scenes << "\n";
    for (const std::string& f : files)
        for (int s = 1; s <= seeds; ++s)
            inputs.push_back(renderScene(f, uint64_t(s)));

    LccpParams pclParams = LccpParams::preset(smx::lccp::Preset::P1);
    pclParams.remove_ground_plane = true;
    LccpParams orgParams = pclParams;
    orgParams.implementation = Implementation::Organized;
    std::cout << fmt::format("smx_bench_segmentation: {} clouds, P1 with ground-plane removal, median of {} runs each "
                             "(alternating); organized with {} threads, {} cores\n",
                             inputs.size(), repeat, orgParams.threads, std::thread::hardware_concurrency());
    std::cout << fmt::format("\n  {:<22} {:>8} {:>8} {:>6} | {:>8} {:>8} {:>6} | {:>6} | {:>9} {:>9}\n", "cloud",
                             "PCL ms", "org ms", "x", "PCL sv+L", "org sv+L", "x", "WOv", "segs PCL", "segs org");
    double minRatio = 1e9, minRatioTotal = 1e9, minWov = 1e9;
    Measures mPcl, mOrg;
    for (const Input& in : inputs) {
        Timed a, b;
        for (int i = 0; i < repeat; ++i) {
            runOnce(in.cloud, pclParams, a);
            runOnce(in.cloud, orgParams, b);
        }
        const double ratio = median(a.svLccp) / std::max(1e-9, median(b.svLccp));
        const double ratioTotal = median(a.total) / std::max(1e-9, median(b.total));
        const double wov = ev::evaluateSegmentation(a.first.labels, b.first.labels).wov;
        minRatio = std::min(minRatio, ratio);
        minRatioTotal = std::min(minRatioTotal, ratioTotal);
        minWov = std::min(minWov, wov);
        std::cout << fmt::format(
            "  {:<22} {:>8.1f} {:>8.1f} {:>6.2f} | {:>8.1f} {:>8.1f} {:>6.2f} | {:>6.3f} | {:>9} {:>9}\n", in.name,
            median(a.total), median(b.total), ratioTotal, median(a.svLccp), median(b.svLccp), ratio, wov,
            a.first.segments.size(), b.first.segments.size());
        if (in.truth) {
            mPcl.add(ev::evaluateSegmentation(*in.truth, a.first.labels));
            mOrg.add(ev::evaluateSegmentation(*in.truth, b.first.labels));
        }
    }
    if (inputs.empty()) {
        std::cout << "no cloud to measure\n";
        return 0;
    }
    if (!mPcl.wov.empty()) {
        std::cout << fmt::format("\n  segmentation measures against the simulator's ground truth (appendix B), mean of "
                                 "{} simulated clouds:\n",
                                 mPcl.wov.size());
        std::cout << fmt::format("  {:<10} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "", "WOv", "fp", "fn", "F_os",
                                 "F_us", "segs");
        for (const auto& [name, m] : {std::pair<const char*, const Measures*>{"PCL", &mPcl}, {"organized", &mOrg}})
            std::cout << fmt::format("  {:<10} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.1f}\n", name,
                                     mean(m->wov), mean(m->fp), mean(m->fn), mean(m->fos), mean(m->fus), mean(m->segs));
        std::cout << "  (push verification measures: smx_eval push-verification --lccp-implementation pcl|organized)\n";
    }
    std::cout << "\n";
    std::cout << fmt::format("{} supervoxels + LCCP >= 2x faster than PCL's on every cloud (lowest {:.2f}x; whole "
                             "segment() call with the shared ground removal: lowest {:.2f}x)\n",
                             minRatio >= 2.0 ? "PASS" : "MISS", minRatio, minRatioTotal);
    std::cout << fmt::format("{} weighted overlap with PCL's labels >= 0.95 on every cloud (lowest {:.3f})\n",
                             minWov >= 0.95 ? "PASS" : "MISS", minWov);
    if (!mPcl.wov.empty()) {
        const bool noWorse = mean(mOrg.wov) >= mean(mPcl.wov) - 0.005 && mean(mOrg.fus) <= mean(mPcl.fus) + 0.005 &&
                             mean(mOrg.fos) <= mean(mPcl.fos) + 0.005;
        std::cout << fmt::format("{} segmentation measures of the simulated scenes no worse (WOv, F_os, F_us within "
                                 "0.005 of PCL's)\n",
                                 noWorse ? "PASS" : "MISS");
    }
    return 0;
}
