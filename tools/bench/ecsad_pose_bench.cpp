// Pose estimation benchmark (issue 7): section 6.2's edge variant against its surface variant (ECSAD
// features at every down-sampled point) on the same simulated scenes (smx_ecsad's makePoseScene: a block
// or box on a table behind 0-3 occluders, Kinect-like view, known pose), and on the milk carton of
// ../shared/data/pcl when it is there. Per pose: the scene's features, matching, RANSAC and ICP (the model
// is described once, as the PoseEstimator does); both variants on two threads (ECSAD in parallel).
// Prints the figures and the recognition rate of both; exit status 0 unless the edge variant is less than
// twice as fast (median over the scenes).
#include <smx/ecsad/pose.h>
#include <smx/ecsad/shapes.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace smx::ecsad;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

struct Run
{
    PoseResult result;
    double model_seconds = 0;
    bool correct = false;
};

PoseParams base;

Run run(const Cloud::Ptr& model, const Cloud::Ptr& scene, bool edges, const Eigen::Vector3f& viewpoint,
        const EdgeForest& forest, const std::vector<Eigen::Matrix4f>& truths)
{
    PoseParams p = base;
    p.edges = edges;
    p.scene_viewpoint = viewpoint;
    Run r;
    const PoseFeatures fo = poseFeatures(model, PoseSide::Object, p, &forest);
    r.model_seconds = fo.seconds;
    r.result = estimatePose(fo, poseFeatures(scene, PoseSide::Scene, p, &forest), p);
    for (const auto& t : truths)
        r.correct = r.correct || poseWithin(r.result.pose, t);
    return r;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"Edge-based against surface-based pose estimation (section 6.2) on the same scenes"};
    int scenes = 8;
    unsigned seed = 1;
    std::string forest_file = std::string(SMX_SOURCE_DIR) + "/config/models/ecsad_edges.yml.gz";
    app.add_option("--scenes", scenes, "simulated scenes")->check(CLI::Range(1, 1000));
    app.add_option("--seed", seed, "scene i is drawn from seed * 1000 + i (as smx eval ecsad-pose)");
    app.add_option("--forest", forest_file, "the edge forest");
    app.add_option("--match-radius", base.match_radius, "descriptor matches within this distance")->capture_default_str();
    app.add_option("--max-matches", base.max_matches, "per object feature at most this many (0: all)")->capture_default_str();
    app.add_option("--threads", base.threads, "ECSAD threads (0: one per core)")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    EdgeForest forest;
    try {
        forest.load(forest_file);
    } catch (const std::exception& e) {
        fmt::print(stderr, "--forest {}\n", e.what());
        return 2;
    }
    const std::vector<ShapeKind> kinds = {ShapeKind::LBlock, ShapeKind::TBlock, ShapeKind::ChamferedBlock, ShapeKind::Box};
    fmt::print("{} simulated Kinect-like scenes (seed {}); time a pose = the scene's features + matching + RANSAC + "
               "ICP\n\n",
               scenes, seed);
    fmt::print("  scene  object            occl.  points |   edges: ms  feat. ok |  surface: ms   feat. ok | surface/edges\n");
    std::vector<double> te, ts, se, ss; // whole pose; matching + RANSAC + ICP alone
    int ok_e = 0, ok_s = 0;
    for (int i = 0; i < scenes; ++i) {
        std::mt19937 rng(seed * 1000u + unsigned(i));
        const ShapeKind kind = kinds[size_t(i) % kinds.size()];
        const PoseScene ps = makePoseScene(kind, i % 4, Sensor::Kinect, rng);
        const auto model = pcl::make_shared<Cloud>(ps.model), scene = pcl::make_shared<Cloud>(ps.view.points);
        std::vector<Eigen::Matrix4f> truths;
        for (const auto& s : ps.symmetries)
            truths.push_back(ps.truth * s);
        const Run e = run(model, scene, true, ps.camera, forest, truths);
        const Run s = run(model, scene, false, ps.camera, forest, truths);
        te.push_back(e.result.seconds);
        ts.push_back(s.result.seconds);
        se.push_back(e.result.seconds - e.result.seconds_features);
        ss.push_back(s.result.seconds - s.result.seconds_features);
        ok_e += e.correct;
        ok_s += s.correct;
        fmt::print("  {:>5}  {:<16} {:>5.0f}% {:>7} | {:>11.0f} {:>5} {:>3} | {:>12.0f} {:>6} {:>3} | {:>8.2f}x\n", i,
                   shapeName(kind), 100 * ps.occlusion, e.result.scene_points, 1000 * e.result.seconds,
                   e.result.scene_features, e.correct ? "yes" : "no", 1000 * s.result.seconds, s.result.scene_features,
                   s.correct ? "yes" : "no", s.result.seconds / e.result.seconds);
        for (const Run* r : {&e, &s})
            fmt::print(stderr, "         {}: features {:.0f} ms (model {:.0f} ms, {} features), {} correspondences, {} iterations "
                       "({} hypotheses), {}, {:.1f} % inliers\n",
                       r == &e ? "edges" : "surface", 1000 * r->result.seconds_features, 1000 * r->model_seconds,
                       r->result.object_features, r->result.correspondences, r->result.iterations, r->result.hypotheses,
                       r->result.converged ? "converged" : "not converged", 100 * r->result.inlier_fraction);
    }
    const double ratio = median(ts) / median(te);
    fmt::print("\n  median ms a pose: edges {:.0f}, surface {:.0f} (surface / edges {:.2f}x)\n", 1000 * median(te),
               1000 * median(ts), ratio);
    fmt::print("  of that, matching + RANSAC + ICP (the features given): edges {:.0f}, surface {:.0f} ({:.2f}x)\n",
               1000 * median(se), 1000 * median(ss), median(ss) / std::max(1e-9, median(se)));
    fmt::print("  recognition rate (12 deg, 5 mm): edges {}/{} ({:.2f}), surface {}/{} ({:.2f})\n", ok_e, scenes,
               double(ok_e) / scenes, ok_s, scenes, double(ok_s) / scenes);

    const std::string data = std::string(SMX_SHARED_DATA) + "/pcl/";
    if (std::filesystem::exists(data + "milk_color.pcd") && std::filesystem::exists(data + "milk_cartoon_all_small_clorox.pcd")) {
        auto model = pcl::make_shared<Cloud>(), scene = pcl::make_shared<Cloud>();
        pcl::io::loadPCDFile(data + "milk_color.pcd", *model);
        pcl::io::loadPCDFile(data + "milk_cartoon_all_small_clorox.pcd", *scene);
        Eigen::Vector4f c;
        pcl::compute3DCentroid(*model, c); // the model frame at its centroid; it was cut from the scene
        Eigen::Matrix4f truth = Eigen::Matrix4f::Identity();
        truth.topRightCorner<3, 1>() = c.head<3>();
        pcl::transformPointCloud(*model, *model, Eigen::Matrix4f(truth.inverse()));
        const Run e = run(model, scene, true, Eigen::Vector3f::Zero(), forest, {truth});
        const Run s = run(model, scene, false, Eigen::Vector3f::Zero(), forest, {truth});
        fmt::print("\n  milk_color.pcd in milk_cartoon_all_small_clorox.pcd ({} voxels): edges {:.0f} ms, {:.1f} % inliers, "
                   "{}; surface {:.0f} ms, {:.1f} % inliers, {} ({:.2f}x; matching + RANSAC + ICP {:.0f} / {:.0f} ms)\n",
                   e.result.scene_points, 1000 * e.result.seconds, 100 * e.result.inlier_fraction,
                   e.correct ? "recognized" : "NOT recognized", 1000 * s.result.seconds, 100 * s.result.inlier_fraction,
                   s.correct ? "recognized" : "NOT recognized", s.result.seconds / e.result.seconds,
                   1000 * (e.result.seconds - e.result.seconds_features), 1000 * (s.result.seconds - s.result.seconds_features));
    } else {
        fmt::print("\n  milk carton: skipped ({} not found)\n", data);
    }
    const bool pass = ratio >= 2;
    fmt::print("\ntarget: the edge variant at least 2x faster than the surface variant: {:.2f}x {}\n", ratio,
               pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
}
