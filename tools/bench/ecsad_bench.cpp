// ECSAD benchmark (issue 7): the descriptor against PCL's FPFH and SHOT on the same points, as the
// paper's section 6.1 timing ("almost twice as fast as SHOT and FPFH"). The cloud is down-sampled once
// (4 mm); every descriptor is computed at every down-sampled point with the same support radius (20 mm)
// and that cloud as its support. FPFH and SHOT need normals, which ECSAD makes itself: they are timed
// with their normal estimation (the like-for-like figure) and without. Single-threaded throughout.
// Prints the figures; the exit status is 0 unless ECSAD is less than twice as fast as both.
#include <smx/ecsad/ecsad_estimation.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/shot.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/io/pcd_io.h>
#include <pcl/search/kdtree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

double millis(const std::function<void()>& f, int repeat)
{
    std::vector<double> t;
    for (int k = 0; k < repeat; ++k) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2]; // the median run
}

// A synthetic table top when the shared scene is missing: a 60 x 40 cm table, two boxes and a cylinder,
// sampled at 1 mm.
Cloud::Ptr syntheticScene()
{
    auto c = pcl::make_shared<Cloud>();
    for (float x = -0.3f; x <= 0.3f; x += 0.001f)
        for (float y = -0.2f; y <= 0.2f; y += 0.001f)
            c->push_back({x, y, 0});
    const auto box = [&](float cx, float cy, float sx, float sy, float sz) {
        for (float a = -sx / 2; a <= sx / 2; a += 0.001f)
            for (float b = -sy / 2; b <= sy / 2; b += 0.001f)
                c->push_back({cx + a, cy + b, sz});
        for (float a = -sx / 2; a <= sx / 2; a += 0.001f)
            for (float h = 0; h <= sz; h += 0.001f) {
                c->push_back({cx + a, cy - sy / 2, h});
                c->push_back({cx + a, cy + sy / 2, h});
            }
        for (float b = -sy / 2; b <= sy / 2; b += 0.001f)
            for (float h = 0; h <= sz; h += 0.001f) {
                c->push_back({cx - sx / 2, cy + b, h});
                c->push_back({cx + sx / 2, cy + b, h});
            }
    };
    box(-0.12f, 0.05f, 0.08f, 0.06f, 0.1f);
    box(0.1f, -0.06f, 0.12f, 0.1f, 0.05f);
    for (float t = 0; t < 6.2832f; t += 0.001f / 0.04f)
        for (float h = 0; h <= 0.15f; h += 0.001f)
            c->push_back({0.05f + 0.04f * std::cos(t), 0.1f + 0.04f * std::sin(t), h});
    return c;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"ECSAD against PCL's FPFH and SHOT on the same down-sampled points (single-threaded)"};
    std::string path = std::string(SMX_DATA_DIR) + "/pcl/milk_cartoon_all_small_clorox.pcd";
    float resolution = 0.004f;
    int repeat = 3;
    app.add_option("--cloud", path, "PCD file (XYZ used); a synthetic table top when it does not exist");
    app.add_option("--resolution", resolution, "down-sampling resolution in m (support 5x)")->check(CLI::Range(0.001, 0.05));
    app.add_option("--repeat", repeat, "runs of each, the median counts")->check(CLI::Range(1, 50));
    CLI11_PARSE(app, argc, argv);

    auto input = pcl::make_shared<Cloud>();
    std::string source = path;
    if (std::filesystem::exists(path)) {
        if (pcl::io::loadPCDFile(path, *input) < 0) {
            fmt::print(stderr, "{}: cannot be read as a PCD file\n", path);
            return 2;
        }
    } else {
        source = "synthetic table top (" + path + " not found)";
        input = syntheticScene();
    }
    auto finite = pcl::make_shared<Cloud>();
    for (const auto& p : input->points)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(p);
    auto points = pcl::make_shared<Cloud>();
    pcl::UniformSampling<pcl::PointXYZ> us;
    us.setInputCloud(finite);
    us.setRadiusSearch(resolution);
    us.filter(*points);
    const float radius = 5 * resolution;
    fmt::print("{}: {} finite points, {} after {:.0f} mm down-sampling; support {:.0f} mm; median of {} runs\n",
               source, finite->size(), points->size(), resolution * 1000, radius * 1000, repeat);

    // ECSAD: everything from the down-sampled points (resolution 0: no second down-sampling).
    smx::ecsad::EstimationParams ep;
    ep.resolution = 0;
    ep.support_radius = radius;
    smx::ecsad::EcsadEstimation ecsad(ep);
    ecsad.setInputCloud(points);
    smx::ecsad::EcsadCloud ecsad_out;
    const double t_ecsad = millis([&] { ecsad.compute(ecsad_out); }, repeat);

    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(points);
    ne.setSearchMethod(tree);
    ne.setRadiusSearch(radius);
    const double t_normals = millis([&] { ne.compute(*normals); }, repeat);

    // FPFH and SHOT on the same points, normals and support.
    const auto describe = [&](auto& estimator, auto& out) {
        estimator.setInputCloud(points);
        estimator.setInputNormals(normals);
        estimator.setSearchMethod(tree);
        estimator.setRadiusSearch(radius);
        return millis([&] { estimator.compute(out); }, repeat);
    };
    pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
    pcl::PointCloud<pcl::FPFHSignature33> fpfh_out;
    const double t_fpfh = describe(fpfh, fpfh_out);
    pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> shot;
    pcl::PointCloud<pcl::SHOT352> shot_out;
    const double t_shot = describe(shot, shot_out);

    size_t valid = 0;
    for (const auto& d : ecsad_out.descriptors)
        valid += d.valid ? 1 : 0;
    const double n = static_cast<double>(points->size());
    fmt::print("\n  descriptor             dims   total ms   us/point   ECSAD faster by\n");
    const auto row = [&](const std::string& name, int dims, double ms) {
        fmt::print("  {:<22} {:>4} {:>10.1f} {:>10.2f} {:>14.2f}x\n", name, dims, ms, 1000 * ms / n, ms / t_ecsad);
    };
    row("ECSAD (own frame)", 30, t_ecsad);
    row("FPFH + normals", 33, t_fpfh + t_normals);
    row("SHOT + normals", 352, t_shot + t_normals);
    row("FPFH (normals given)", 33, t_fpfh);
    row("SHOT (normals given)", 352, t_shot);
    row("normals alone", 0, t_normals);
    fmt::print("  ECSAD: {} of {} points with a descriptor (the others have < 5 support points)\n", valid,
               points->size());
    const double vs_fpfh = (t_fpfh + t_normals) / t_ecsad, vs_shot = (t_shot + t_normals) / t_ecsad;
    const bool pass = vs_fpfh >= 2 && vs_shot >= 2;
    fmt::print("\ntarget: ECSAD at least 2x faster than FPFH and SHOT (with their normals): {:.2f}x, {:.2f}x {}\n",
               vs_fpfh, vs_shot, pass ? "PASS" : "MISS");
    return pass ? 0 : 1;
}
