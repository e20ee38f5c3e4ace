// Sections 4-5: smoothing over the ten closest points, non-maximum suppression with eq. 1-3 both ways,
// the curvature baselines, and the forest's votes.
#include <smx/ecsad/edges.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <unistd.h>

using namespace smx::ecsad;
using Catch::Detail::Approx;

namespace {

pcl::PointCloud<pcl::PointXYZ> cloudOf(const std::vector<Eigen::Vector3f>& pts)
{
    pcl::PointCloud<pcl::PointXYZ> c;
    for (const auto& p : pts)
        c.push_back({p.x(), p.y(), p.z()});
    return c;
}

// n rows of `dims` features uniform in [0, 1) from rng, each labelled 1 where edge(row), else 0.
template <class Edge>
void uniformRows(std::mt19937& rng, int n, int dims, Edge edge, std::vector<std::vector<float>>& x, std::vector<int>& y)
{
    std::uniform_real_distribution<float> u(0, 1);
    for (int i = 0; i < n; ++i) {
        std::vector<float> row;
        for (int d = 0; d < dims; ++d)
            row.push_back(u(rng));
        y.push_back(edge(row) ? 1 : 0);
        x.push_back(row);
    }
}

} // namespace

TEST_CASE("edges: confidences averaged over the ten closest points")
{
    // 41 points 1 mm apart on a line; only the middle one (index 20) has confidence 10. Its ten closest
    // are itself and 4 or 5 on each side: every one of those ten has it among its own ten closest? Not
    // all: the point itself averages 10 / 10 = 1; a point 15 mm away has no 10 within its ten: 0.
    std::vector<Eigen::Vector3f> pts;
    std::vector<float> c;
    for (int i = 0; i <= 40; ++i) {
        pts.emplace_back(0.001f * i, 0, 0);
        c.push_back(i == 20 ? 10.0f : 0.0f);
    }
    const auto s = smoothConfidences(cloudOf(pts), c);
    CHECK(s[20] == Approx(1.0));
    CHECK(s[19] == Approx(1.0));
    CHECK(s[35] == 0);
    CHECK(s[0] == 0);
    CHECK_THROWS_WITH(smoothConfidences(cloudOf(pts), std::vector<float>(3, 0)), Catch::Contains("3 confidences for 41"));
}

TEST_CASE("edges: non-maximum suppression thins parallel responses to the strongest line (eq. 1-3)")
{
    // Three parallel lines along x, 2 mm apart, confidence 5 / 9 / 5: the middle line suppresses the
    // outer ones (higher, not collinear, same direction). Along the middle line the confidences rise and
    // fall (8.5 .. 9): collinear points do not suppress each other (eq. 2), all stay.
    std::vector<Eigen::Vector3f> pts, dirs;
    std::vector<float> c;
    for (int i = 0; i < 30; ++i)
        for (int line = -1; line <= 1; ++line) {
            pts.emplace_back(0.002f * i, 0.002f * line, 0);
            dirs.emplace_back(1, 0, 0);
            c.push_back(line == 0 ? 8.5f + 0.5f * std::abs(std::sin(0.3f * i)) : 5.0f);
        }
    const auto keep = suppressNonMaxima(cloudOf(pts), c, dirs);
    int middle = 0, outer = 0;
    for (size_t i = 0; i < pts.size(); ++i)
        (pts[i].y() == 0 ? middle : outer) += keep[i] ? 1 : 0;
    CHECK(middle == 30);
    CHECK(outer == 0);
}

TEST_CASE("edges: orthogonal edges do not suppress each other (eq. 3), weak points are no candidates")
{
    // A cross: a strong line along x and a weaker one along y through the origin region, 2 mm steps.
    std::vector<Eigen::Vector3f> pts, dirs;
    std::vector<float> c;
    for (int i = -10; i <= 10; ++i) {
        if (i == 0) continue;
        pts.emplace_back(0.002f * i, 0, 0);
        dirs.emplace_back(1, 0, 0);
        c.push_back(9);
        pts.emplace_back(0, 0.002f * i, 0);
        dirs.emplace_back(0, 1, 0);
        c.push_back(6);
    }
    pts.emplace_back(0.05f, 0.05f, 0);
    dirs.emplace_back(1, 0, 0);
    c.push_back(0.5f);
    SuppressionParams p;
    p.min_confidence = 1;
    const auto keep = suppressNonMaxima(cloudOf(pts), c, dirs, p);
    size_t kept = 0;
    for (size_t i = 0; i + 1 < pts.size(); ++i)
        kept += keep[i] ? 1 : 0;
    CHECK(kept == pts.size() - 1);
    CHECK_FALSE(keep.back()); // below min_confidence
    // With the directions of the y line turned to x, the x line suppresses them: point 1, (0, -20 mm), has
    // (+-2 mm, 0) among its 20 closest candidates, stronger (9 > 6), the same direction, and the line to
    // it 84 deg from x (> 67.5 deg, eq. 2).
    for (size_t i = 1; i + 1 < dirs.size(); i += 2)
        dirs[i] = Eigen::Vector3f(1, 0, 0);
    const auto keep2 = suppressNonMaxima(cloudOf(pts), c, dirs, p);
    CHECK_FALSE(keep2[1]);
    CHECK(keep2[0]);
}

TEST_CASE("edges: surface variation is zero on a plane and high on an edge")
{
    std::vector<Eigen::Vector3f> plane, edge;
    for (int i = -10; i <= 10; ++i)
        for (int j = -10; j <= 10; ++j) {
            plane.emplace_back(0.002f * i, 0.002f * j, 0);
            edge.emplace_back(0.002f * i, 0.002f * j * 0.7071f, -0.002f * std::abs(j) * 0.7071f); // 90 deg
        }
    const auto p = surfaceVariation(cloudOf(plane), 0.01f);
    const auto e = surfaceVariation(cloudOf(edge), 0.01f);
    CHECK(p[220] == Approx(0).margin(1e-6)); // the centre point (i = j = 0)
    CHECK(e[220] > 0.01f);
    const auto m = multiScaleSurfaceVariation(cloudOf(edge), 0.005f);
    CHECK(m[220] > 0.01f);
}

TEST_CASE("edges: the forest's confidence is the number of trees voting edge, saved and loaded")
{
    // Two features; edge when the first is above 0.5, the second is noise.
    std::mt19937 rng(2);
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    uniformRows(
        rng, 2000, 2, [](const std::vector<float>& r) { return r[0] > 0.5f; }, x, y);
    EdgeForest f;
    CHECK_FALSE(f.trained());
    CHECK_THROWS_WITH(f.edgeVotes(x), Catch::Contains("not trained"));
    f.train(x, y);
    CHECK(f.trained());
    CHECK(f.treeCount() == 30);
    const auto v = f.edgeVotes({{0.9f, 0.2f}, {0.1f, 0.7f}, {0.5f, 0.5f}});
    CHECK(v[0] >= 28);
    CHECK(v[1] <= 2);
    const std::string path =
        (std::filesystem::temp_directory_path() / ("smx_ecsad_forest_" + std::to_string(::getpid()) + ".yml")).string();
    f.save(path);
    EdgeForest g;
    g.load(path);
    CHECK(g.featureCount() == 2);
    CHECK(g.edgeVotes({{0.9f, 0.2f}, {0.1f, 0.7f}, {0.5f, 0.5f}}) == v);
    CHECK_THROWS_WITH(g.edgeVotes({{0.9f}}), Catch::Contains("row 0 has 1 features, expected 2"));
    std::ofstream(path) << "not a forest\n";
    CHECK_THROWS_WITH(g.load(path), Catch::Contains(path + ": not an OpenCV random forest"));
    std::remove(path.c_str());
    CHECK_THROWS_WITH(f.train(x, std::vector<int>(x.size(), 2)), Catch::Contains("label 2 of row 0"));
    // Training is reproducible: the same rows and seed write the same file (the shipped model relies on it).
    const auto slurp = [](const std::string& file) {
        std::ifstream in(file, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EdgeForest a, b;
    a.train(x, y);
    b.train(x, y);
    a.save(path);
    const std::string first = slurp(path);
    b.save(path);
    CHECK(slurp(path) == first);
    std::remove(path.c_str());
}

TEST_CASE("edges: the forest's own tree walk votes as OpenCV's getVotes")
{
    std::mt19937 rng(3);
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    // A boundary across two features: splits on both.
    uniformRows(
        rng, 3000, 3, [](const std::vector<float>& r) { return r[0] + 0.5f * r[1] > 0.8f; }, x, y);
    std::uniform_real_distribution<float> u(0, 1);
    EdgeForest f;
    f.train(x, y);
    std::vector<std::vector<float>> probe(x.begin(), x.begin() + 500);
    for (int i = 0; i < 200; ++i)
        probe.push_back({u(rng) * 2 - 0.5f, u(rng) * 2 - 0.5f, u(rng)}); // outside the training range too
    const auto ours = f.edgeVotes(probe), theirs = f.openCvVotes(probe);
    CHECK(ours == theirs);
    CHECK(std::count_if(ours.begin(), ours.end(), [](float v) { return v > 0 && v < 30; }) > 0); // not all unanimous
    // The shipped forest on ECSAD-like rows (sums around pi).
    EdgeForest shipped;
    shipped.load(std::string(SMX_SOURCE_DIR) + "/config/models/ecsad_edges.yml.gz");
    std::vector<std::vector<float>> rows;
    std::normal_distribution<float> g(3.14159f, 0.4f);
    for (int i = 0; i < 2000; ++i) {
        std::vector<float> r(30);
        for (float& v : r)
            v = g(rng);
        rows.push_back(r);
    }
    CHECK(shipped.edgeVotes(rows) == shipped.openCvVotes(rows));
}

TEST_CASE("edges: smoothing from the points ECSAD kept equals the search")
{
    // A noisy plane at 4 mm: every point has more than ten points within the 20 mm support.
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.06f, 0.06f);
    std::normal_distribution<float> g(0, 0.0005f);
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (int i = 0; i < 3000; ++i)
        cloud->push_back({u(rng), u(rng), g(rng)});
    EstimationParams p;
    p.keep_nearest = 10;
    p.threads = 2;
    EcsadEstimation est(p);
    est.setInputCloud(cloud);
    EcsadCloud d;
    est.compute(d);
    REQUIRE(d.nearest_k == 10);
    REQUIRE(d.nearest.size() == 10 * d.points.size());
    std::vector<float> conf;
    for (size_t i = 0; i < d.points.size(); ++i)
        conf.push_back(static_cast<float>(i % 7));
    const auto searched = smoothConfidences(d.points, conf, 10), kept = smoothConfidences(d, conf, 10);
    REQUIRE(kept.size() == searched.size());
    size_t differ = 0;
    for (size_t i = 0; i < kept.size(); ++i)
        differ += std::abs(kept[i] - searched[i]) > 1e-5f ? 1 : 0;
    CHECK(differ == 0);
    // Threads do not change the descriptors.
    p.threads = 1;
    EcsadEstimation one(p);
    one.setInputCloud(cloud);
    EcsadCloud d1;
    one.compute(d1);
    REQUIRE(d1.descriptors.size() == d.descriptors.size());
    bool same = d1.nearest == d.nearest;
    for (size_t i = 0; i < d.descriptors.size() && same; ++i)
        same = d1.descriptors[i].ecsad.values == d.descriptors[i].ecsad.values;
    CHECK(same);
    p.keep_nearest = -1;
    CHECK_THROWS_WITH(EcsadEstimation(p), Catch::Contains("keep_nearest -1 is negative"));
}
