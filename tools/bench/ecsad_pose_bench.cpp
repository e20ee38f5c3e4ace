// Pose estimation benchmark (issue 7): section 6.2's edge variant against its surface variant (ECSAD
// features at every down-sampled point) on the same simulated scenes (smx_ecsad's makePoseScene: an
// assembly or a block on a table behind 0-3 occluders, Kinect-like view, known pose), and on views of the
// milk carton of data/pcl behind a virtual occluder (occludedView) when it is there; beside them
// the edge variant with the table plane removed first. Per pose: the scene's features, matching, RANSAC and
// ICP (the model is described once, as the PoseEstimator does); on two threads (ECSAD in parallel).
// Prints the figures and the recognition rates; exit status 0 unless the edge variant is less than twice
// as fast as the surface variant (median over the carton's views, or over the simulated scenes without the
// data) or takes more than 500 ms a pose on the simulated scenes (median).
#include <smx/ecsad/pose.h>
#include <smx/datasets/shapes.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace smx::ecsad;
using namespace smx::datasets;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

struct Run
{
    PoseResult result;
    double model_seconds = 0, descriptor_seconds = 0;
    size_t scene_points = 0; // left after the plane's removal
    bool correct = false;
};

PoseParams base;
float table = 0.005f; // the third variant's plane removal (m)

Run run(const Cloud::Ptr& model, const Cloud::Ptr& scene, bool edges, float remove_plane, const Eigen::Vector3f& viewpoint,
        const EdgeForest& forest, const std::vector<Eigen::Matrix4f>& truths)
{
    PoseParams p = base;
    p.edges = edges;
    p.remove_plane = remove_plane;
    p.scene_viewpoint = viewpoint;
    Run r;
    const PoseFeatures fo = poseFeatures(model, PoseSide::Object, p, &forest);
    r.model_seconds = fo.seconds;
    const PoseFeatures fs = poseFeatures(scene, PoseSide::Scene, p, &forest);
    r.descriptor_seconds = fs.seconds_descriptors;
    r.scene_points = fs.points->size();
    r.result = estimatePose(fo, fs, p);
    for (const auto& t : truths)
        r.correct = r.correct || poseWithin(r.result.pose, t);
    return r;
}

// The variants over one series of scenes: times (whole, and matching + RANSAC + ICP) and recognition.
// [0] edges, [1] surface (section 6.2 both), [2] edges with the table plane removed first.
struct Tally
{
    static constexpr const char* kNames[3] = {"edges", "surface", "edges, table removed"};
    std::vector<double> whole[3], stage[3];
    int ok[3] = {0, 0, 0};

    // Adds one scene; returns its table columns.
    std::string add(const Run (&runs)[3])
    {
        for (int v = 0; v < 3; ++v) {
            const Run& r = runs[v];
            whole[v].push_back(r.result.seconds);
            stage[v].push_back(r.result.seconds - r.result.seconds_features);
            ok[v] += r.correct ? 1 : 0;
            fmt::print(stderr, "         {}: features {:.0f} ms (ECSAD {:.0f} ms on {} points; model {:.0f} ms, {} features), {} "
                       "correspondences, {} iterations ({} hypotheses), {}, {:.1f} % inliers\n",
                       kNames[v], 1000 * r.result.seconds_features, 1000 * r.descriptor_seconds, r.scene_points,
                       1000 * r.model_seconds, r.result.object_features, r.result.correspondences, r.result.iterations,
                       r.result.hypotheses, r.result.converged ? "converged" : "not converged", 100 * r.result.inlier_fraction);
        }
        const Run &e = runs[0], &s = runs[1], &t = runs[2];
        return fmt::format("{:>7} | {:>11.0f} {:>5} {:>3} | {:>12.0f} {:>6} {:>3} | {:>8.2f}x | {:>9.0f} {:>5} {:>3}",
                           e.result.scene_points, 1000 * e.result.seconds, e.result.scene_features, e.correct ? "yes" : "no",
                           1000 * s.result.seconds, s.result.scene_features, s.correct ? "yes" : "no",
                           s.result.seconds / e.result.seconds, 1000 * t.result.seconds, t.result.scene_features,
                           t.correct ? "yes" : "no");
    }

    double medianMs(int v) const { return 1000 * median(whole[v]); }
    double maxMs(int v) const { return whole[v].empty() ? 0 : 1000 * *std::max_element(whole[v].begin(), whole[v].end()); }

    // Prints the medians and rates; returns surface / edges of the whole pose.
    double summary() const
    {
        const size_t n = whole[0].size();
        const double ratio = median(whole[1]) / std::max(1e-9, median(whole[0]));
        fmt::print("\n  median ms a pose: edges {:.0f}, surface {:.0f} (surface / edges {:.2f}x); edges with the table removed "
                   "{:.0f} (max {:.0f})\n",
                   medianMs(0), medianMs(1), ratio, medianMs(2), maxMs(2));
        fmt::print("  of that, matching + RANSAC + ICP (the features given): edges {:.0f}, surface {:.0f} ({:.2f}x)\n",
                   1000 * median(stage[0]), 1000 * median(stage[1]), median(stage[1]) / std::max(1e-9, median(stage[0])));
        fmt::print("  recognition rate (12 deg, 5 mm): edges {}/{} ({:.2f}), surface {}/{} ({:.2f}), edges with the table "
                   "removed {}/{} ({:.2f})\n",
                   ok[0], n, double(ok[0]) / double(n), ok[1], n, double(ok[1]) / double(n), ok[2], n, double(ok[2]) / double(n));
        return ratio;
    }
};

// The three variants on one scene.
void runAll(Run (&runs)[3], const Cloud::Ptr& model, const Cloud::Ptr& scene, const Eigen::Vector3f& viewpoint,
            const EdgeForest& forest, const std::vector<Eigen::Matrix4f>& truths)
{
    runs[0] = run(model, scene, true, 0, viewpoint, forest, truths);
    runs[1] = run(model, scene, false, 0, viewpoint, forest, truths);
    runs[2] = run(model, scene, true, table, viewpoint, forest, truths);
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"Edge-based against surface-based pose estimation (section 6.2) on the same scenes"};
    int scenes = 8;
    unsigned seed = 1;
    std::string forest_file = std::string(SMX_SOURCE_DIR) + "/config/models/ecsad_edges.yml.gz";
    app.add_option("--scenes", scenes, "simulated scenes")->check(CLI::Range(1, 1000));
    int milk_scenes = 8;
    app.add_option("--milk-scenes", milk_scenes, "views of the milk carton behind an occluder (0: none)")->check(CLI::Range(0, 1000));
    app.add_option("--seed", seed, "scene i is drawn from seed * 1000 + i (as smx eval ecsad-pose)");
    app.add_option("--forest", forest_file, "the edge forest");
    app.add_option("--match-radius", base.match_radius, "descriptor matches within this distance")->capture_default_str();
    app.add_option("--max-matches", base.max_matches, "per object feature at most this many (0: all)")->capture_default_str();
    app.add_option("--remove-plane", table, "the third variant: edges, the scene's dominant plane removed within this distance (m)")
        ->check(CLI::Range(0.0001f, 0.1f))
        ->capture_default_str();
    app.add_option("--threads", base.threads, "ECSAD threads (0: one per core)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    EdgeForest forest;
    try {
        forest.load(forest_file);
    } catch (const std::exception& e) {
        fmt::print(stderr, "--forest {}\n", e.what());
        return 2;
    }
    fmt::print("{} simulated Kinect-like scenes (seed {}); time a pose = the scene's features + matching + RANSAC + "
               "ICP\n\n",
               scenes, seed);
    fmt::print("  scene  object            occl.  points |   edges: ms  feat. ok |  surface: ms   feat. ok | surface/edges | "
               "table rem.: ms feat. ok\n");
    Tally simulated;
    for (int i = 0; i < scenes; ++i) {
        std::mt19937 rng(seed * 1000u + unsigned(i));
        const auto [kind, occluders] = poseSeriesEntry(i);
        const PoseScene ps = makePoseScene(kind, occluders, Sensor::Kinect, rng);
        const auto model = pcl::make_shared<Cloud>(ps.model), scene = pcl::make_shared<Cloud>(ps.view.points);
        std::vector<Eigen::Matrix4f> truths;
        for (const auto& s : ps.symmetries)
            truths.push_back(ps.truth * s);
        Run runs[3];
        runAll(runs, model, scene, ps.camera, forest, truths);
        fmt::print("  {:>5}  {:<16} {:>5.0f}% {}\n", i, shapeName(kind), 100 * ps.occlusion, simulated.add(runs));
    }
    const double ratio = simulated.summary();

    // The milk carton behind a virtual occluder (smx_ecsad's occludedView, as smx eval ecsad-pose): the
    // recorded data on which both variants recognize; the target is judged here when the data are there.
    double judged = ratio;
    std::string judged_on = "the simulated scenes";
    const std::string data = std::string(SMX_DATA_DIR) + "/pcl/";
    Cloud milk, kinect;
    if (milk_scenes > 0 && std::filesystem::exists(data + "milk_color.pcd") &&
        std::filesystem::exists(data + "milk_cartoon_all_small_clorox.pcd") && pcl::io::loadPCDFile(data + "milk_color.pcd", milk) == 0 &&
        pcl::io::loadPCDFile(data + "milk_cartoon_all_small_clorox.pcd", kinect) == 0) {
        const CutObject carton = cutObject(kinect, milk);
        fmt::print("\n{} views of the milk carton (milk_color.pcd) in its Kinect scene behind a virtual occluder, the model "
                   "moved by a random pose\n\n",
                   milk_scenes);
        fmt::print("  view  occl.  points |   edges: ms  feat. ok |  surface: ms   feat. ok | surface/edges | table rem.: ms "
                   "feat. ok\n");
        Tally views;
        for (int k = 0; k < milk_scenes; ++k) {
            std::mt19937 rng(seed * 1000u + 500u + unsigned(k));
            const OccludedView v = occludedView(carton, k, milk_scenes, rng);
            const auto model = pcl::make_shared<Cloud>(v.model), scene = pcl::make_shared<Cloud>(v.scene);
            Run runs[3];
            runAll(runs, model, scene, Eigen::Vector3f::Zero(), forest, {v.truth});
            fmt::print("  {:>4} {:>5.0f}% {}\n", k, 100 * v.occlusion, views.add(runs));
        }
        judged = views.summary();
        judged_on = "the milk carton";
    } else {
        fmt::print("\n  milk carton: skipped ({} not found, or --milk-scenes 0)\n", data);
    }
    // The 2x of section 6.2's two variants is judged on the carton where it is there (on the simulated scenes
    // the surface variant mostly runs into the iteration cap); the 500 ms a pose on the simulated scenes, for
    // section 6.2 as written (the table kept), the table-removed variant beside it.
    const bool pass_ratio = judged >= 2;
    const double ms = simulated.medianMs(0);
    const bool pass_time = ms <= 500;
    fmt::print("\ntarget: the edge variant at least 2x faster than the surface variant (on {}): {:.2f}x {}\n", judged_on,
               judged, pass_ratio ? "PASS" : "FAIL");
    fmt::print("target: a pose in at most 500 ms on the simulated scenes (edges, section 6.2; median): {:.0f} ms {} (max {:.0f}; "
               "the table removed first: {:.0f} ms)\n",
               ms, pass_time ? "PASS" : "FAIL", simulated.maxMs(0), simulated.medianMs(2));
    return pass_ratio && pass_time ? 0 : 1;
}
