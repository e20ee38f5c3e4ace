// smx_lccp on plain data: two boxes on a table rendered in code, degenerate clouds, a real Kinect cloud.
#include "lccp_support.h"

#include <smx/lccp/lccp_segmenter.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <random>

using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using smx::lccp::LccpSegmenter;
using Cloud = smx::test::LccpCloud;
using smx::test::bigSegments;
using smx::test::checkConsistent;
using V3 = std::array<double, 3>;

namespace {

struct Box
{
    V3 lo, hi;
};

V3 cross(const V3& a, const V3& b)
{
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 normalized(const V3& a)
{
    const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    return {a[0] / n, a[1] / n, a[2] / n};
}

// Ray/box slab test: the entry distance, or infinity.
double hitBox(const V3& o, const V3& d, const Box& b)
{
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
        if (std::abs(d[k]) < 1e-12) {
            if (o[k] < b.lo[k] || o[k] > b.hi[k]) return std::numeric_limits<double>::infinity();
            continue;
        }
        double a = (b.lo[k] - o[k]) / d[k], c = (b.hi[k] - o[k]) / d[k];
        if (a > c) std::swap(a, c);
        t0 = std::max(t0, a), t1 = std::min(t1, c);
        if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0;
}

const Box kBoxA{{-0.20, -0.05, 0.0}, {-0.05, 0.10, 0.15}};
const Box kBoxB{{0.05, -0.10, 0.0}, {0.20, 0.05, 0.10}};

// A table (z = 0, 1 m x 1 m) with two boxes, seen by a pinhole camera from (0, -0.7, 0.7) looking at
// the table centre; points in the camera frame (x right, y down, z forward), NaN where nothing is hit.
Cloud renderScene(unsigned width, unsigned height)
{
    const double f = 525.0 * width / 640.0, cx = (width - 1) / 2.0, cy = (height - 1) / 2.0;
    const V3 c{0, -0.7, 0.7};
    const V3 z = normalized({0 - c[0], 0 - c[1], 0.05 - c[2]});
    const V3 x = normalized(cross(z, {0, 0, 1}));
    const V3 y = cross(z, x);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.0005);
    Cloud cloud(width, height);
    for (unsigned v = 0; v < height; ++v) {
        for (unsigned u = 0; u < width; ++u) {
            const V3 dc{(u - cx) / f, (v - cy) / f, 1.0};
            const V3 dw{x[0] * dc[0] + y[0] * dc[1] + z[0] * dc[2], x[1] * dc[0] + y[1] * dc[1] + z[1] * dc[2],
                        x[2] * dc[0] + y[2] * dc[1] + z[2] * dc[2]};
            double t = std::numeric_limits<double>::infinity();
            int what = 0;
            if (dw[2] < 0) {
                const double tt = -c[2] / dw[2];
                const double px = c[0] + tt * dw[0], py = c[1] + tt * dw[1];
                if (std::abs(px) < 0.5 && std::abs(py) < 0.5) t = tt, what = 1;
            }
            if (double ta = hitBox(c, dw, kBoxA); ta < t) t = ta, what = 2;
            if (double tb = hitBox(c, dw, kBoxB); tb < t) t = tb, what = 3;
            pcl::PointXYZRGBA& p = cloud.at(u, v);
            if (what == 0) {
                p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
                continue;
            }
            const double s = t * (1.0 + noise(rng));
            p.x = float(s * dc[0]), p.y = float(s * dc[1]), p.z = float(s * dc[2]);
            p.r = what == 2 ? 200 : 80, p.g = what == 3 ? 200 : 80, p.b = 80, p.a = 255;
        }
    }
    cloud.is_dense = false;
    return cloud;
}

// Box centre in the camera frame of renderScene.
std::array<float, 3> toCamera(const V3& w)
{
    const V3 c{0, -0.7, 0.7};
    const V3 z = normalized({0 - c[0], 0 - c[1], 0.05 - c[2]});
    const V3 x = normalized(cross(z, {0, 0, 1}));
    const V3 y = cross(z, x);
    const V3 d{w[0] - c[0], w[1] - c[1], w[2] - c[2]};
    auto dot = [](const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
    return {float(dot(d, x)), float(dot(d, y)), float(dot(d, z))};
}

double secondsOf(const std::function<void()>& f)
{
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

TEST_CASE("presets are the paper's table II values")
{
    const LccpParams p1 = LccpParams::preset(smx::lccp::Preset::P1);
    CHECK(p1.voxel_resolution == Approx(0.005));
    CHECK(p1.seed_resolution == Approx(0.02));
    CHECK(p1.n_filter == 3);
    CHECK(p1.concavity_tolerance_deg == Approx(10));
    CHECK(p1.use_sanity_criterion);
    const LccpParams p2 = LccpParams::preset(smx::lccp::Preset::P2);
    CHECK(p2.voxel_resolution == Approx(0.0075));
    CHECK(p2.seed_resolution == Approx(0.06));
    CHECK(p2.n_filter == 1);
    const LccpParams def;
    CHECK(def.voxel_resolution == p1.voxel_resolution);
}

TEST_CASE("two boxes on a table with the ground plane removed give two segments at the boxes")
{
    const Cloud cloud = renderScene(320, 240);
    LccpParams p;
    p.remove_ground_plane = true;
    const LccpResult r = LccpSegmenter(p).segment(cloud);
    INFO("warning: " << r.warning);
    checkConsistent(cloud, r);
    CHECK(r.ground_found);
    CHECK(r.ground_points > 10000);
    REQUIRE(bigSegments(r, 300) == 2);
    for (const Box& b : {kBoxA, kBoxB}) {
        const auto c = toCamera({(b.lo[0] + b.hi[0]) / 2, (b.lo[1] + b.hi[1]) / 2, (b.lo[2] + b.hi[2]) / 2});
        bool found = false;
        for (const auto& s : r.segments) {
            if (s.points < 300) continue;
            const double d = std::hypot(s.centroid[0] - c[0], s.centroid[1] - c[1], s.centroid[2] - c[2]);
            found = found || d < 0.08;
            for (int k = 0; k < 3; ++k)
                CHECK(s.bbox_min[k] <= s.centroid[k]);
            for (int k = 0; k < 3; ++k)
                CHECK(s.bbox_max[k] >= s.centroid[k]);
        }
        CHECK(found);
    }
}

TEST_CASE("two boxes on a table without ground removal give the table as a segment adjacent to the boxes")
{
    const Cloud cloud = renderScene(320, 240);
    const LccpResult r = LccpSegmenter().segment(cloud);
    INFO("warning: " << r.warning);
    checkConsistent(cloud, r);
    CHECK(r.warning.empty());
    CHECK(bigSegments(r, 300) >= 3);
    CHECK(!r.adjacency.empty());
}

TEST_CASE("an unorganized cloud is segmented like the organized one with labels in its order")
{
    Cloud organized = renderScene(320, 240);
    const Cloud cloud = smx::test::unorganized(organized);
    LccpParams p;
    p.remove_ground_plane = true;
    const LccpResult r = LccpSegmenter(p).segment(cloud);
    checkConsistent(cloud, r);
    CHECK(bigSegments(r, 300) == 2);
}

TEST_CASE("degenerate clouds give an empty segmentation and a warning, with either implementation")
{
    LccpParams withGround;
    withGround.remove_ground_plane = true;
    for (const LccpParams& p : {LccpParams(), withGround}) {
        for (bool camera : {false, true}) {
          for (smx::lccp::Implementation impl : {smx::lccp::Implementation::Pcl, smx::lccp::Implementation::Organized}) {
            LccpParams q = p;
            q.use_single_camera_transform = camera;
            q.implementation = impl;
            CAPTURE(q.remove_ground_plane, camera, smx::lccp::implementationName(impl));
            SECTION("empty")
            {
                const LccpResult r = LccpSegmenter(q).segment(Cloud());
                CHECK(r.labels.empty());
                CHECK(r.segments.empty());
                CHECK(!r.warning.empty());
            }
            SECTION("all NaN, organized")
            {
                Cloud c(64, 48);
                for (auto& pt : c)
                    pt.x = pt.y = pt.z = std::numeric_limits<float>::quiet_NaN();
                c.is_dense = false;
                const LccpResult r = LccpSegmenter(q).segment(c);
                CHECK(r.labels.size() == c.size());
                CHECK(std::all_of(r.labels.begin(), r.labels.end(), [](uint32_t l) { return l == 0; }));
                CHECK(r.segments.empty());
                CHECK(!r.warning.empty());
            }
            SECTION("tiny")
            {
                Cloud c;
                for (int i = 0; i < 5; ++i) {
                    pcl::PointXYZRGBA pt;
                    pt.x = 0.01f * i, pt.y = 0, pt.z = 1;
                    c.push_back(pt);
                }
                const LccpResult r = LccpSegmenter(q).segment(c);
                CHECK(r.labels.size() == 5);
                CHECK(r.segments.empty());
                CHECK(!r.warning.empty());
            }
            SECTION("only a plane: ground removal leaves nothing")
            {
                Cloud c(100, 100);
                for (unsigned v = 0; v < 100; ++v)
                    for (unsigned u = 0; u < 100; ++u)
                        c.at(u, v).x = u * 0.01f, c.at(u, v).y = v * 0.01f, c.at(u, v).z = 1;
                const LccpResult r = LccpSegmenter(q).segment(c);
                CHECK(r.labels.size() == c.size());
                checkConsistent(c, r);
                if (q.remove_ground_plane) CHECK(r.segments.empty());
                if (q.remove_ground_plane) CHECK(!r.warning.empty());
            }
          }
        }
    }
}

TEST_CASE("time per VGA frame of two synthetic boxes with P1 and P2 (printed not asserted)")
{
    const Cloud cloud = renderScene(640, 480);
    for (auto preset : {smx::lccp::Preset::P1, smx::lccp::Preset::P2}) {
        LccpParams p = LccpParams::preset(preset);
        p.remove_ground_plane = true;
        LccpResult r;
        const double s = secondsOf([&] { r = LccpSegmenter(p).segment(cloud); });
        WARN("synthetic VGA " << (preset == smx::lccp::Preset::P1 ? "P1" : "P2") << ": " << s * 1000 << " ms (ground "
                              << r.seconds_ground * 1000 << ", supervoxels " << r.seconds_supervoxels * 1000
                              << ", lccp " << r.seconds_lccp * 1000 << "), " << r.segments.size() << " segments");
        checkConsistent(cloud, r);
        CHECK(bigSegments(r, 1000) == 2);
    }
}

TEST_CASE("milk_cartoon_all_small_clorox.pcd with ground removal has at least 3 segments of 2000 points or more")
{
    const Cloud cloud = smx::test::loadDataCloud("/pcl/milk_cartoon_all_small_clorox.pcd");
    REQUIRE(cloud.width == 640);
    REQUIRE(cloud.height == 480);
    for (bool camera : {false, true}) {
        LccpParams p;
        p.remove_ground_plane = true;
        p.use_single_camera_transform = camera;
        LccpResult r;
        const double s = secondsOf([&] { r = LccpSegmenter(p).segment(cloud); });
        checkConsistent(cloud, r);
        const std::size_t big = bigSegments(r, 2000);
        std::string sizes;
        for (const auto& seg : r.segments)
            if (seg.points >= 2000) sizes += " " + std::to_string(seg.points);
        WARN("milk_cartoon P1 single_camera_transform=" << camera << ": " << big << " segments >= 2000 points ("
                                                        << sizes << " ) of " << r.segments.size() << ", ground "
                                                        << r.ground_points << " points, " << s * 1000 << " ms");
        if (!camera) CHECK(big >= 3);
    }
}

TEST_CASE("one cloud segmented again, after other allocations, gets the same labels (numbered by first pixel)")
{
    const Cloud cloud = smx::test::loadDataCloud("/pcl/milk_cartoon_all_small_clorox.pcd");
    const LccpSegmenter segmenter(LccpParams::preset(smx::lccp::Preset::P1));
    const LccpResult first = segmenter.segment(cloud);
    REQUIRE(first.segments.size() > 10);
    // PCL orders supervoxel voxels by address: other allocations in between permuted its labels
    // (measured before the renumbering: 237,490 of 307,200 labels differed on the second run).
    std::vector<std::vector<char>> heap;
    for (int i = 0; i < 3000; ++i) heap.emplace_back(64 + i % 300);
    const LccpResult again = segmenter.segment(cloud);
    CHECK(again.labels == first.labels);
    REQUIRE(again.segments.size() == first.segments.size());
    for (std::size_t i = 0; i < first.segments.size(); ++i) CHECK(again.segments[i].points == first.segments[i].points);
    // Labels 1..N appear in order of their first pixel.
    uint32_t next = 1;
    for (uint32_t l : first.labels) {
        if (l == 0 || l < next) continue;
        CHECK(l == next);
        ++next;
    }
}

namespace {

double angleDeg(const std::array<float, 4>& a, const std::array<float, 4>& b)
{
    const double dot = double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
    return std::acos(std::min(1.0, std::abs(dot))) * 180.0 / M_PI;
}

} // namespace

TEST_CASE("the sampled ground fit gives the plane of PCL's RANSAC on every point on the test clouds")
{
    std::vector<std::pair<std::string, Cloud>> clouds{{"boxes 320x240", renderScene(320, 240)},
                                                      {"boxes VGA", renderScene(640, 480)}};
    clouds.emplace_back("boxes unorganized", smx::test::unorganized(clouds[0].second));
    clouds.emplace_back("milk_cartoon", smx::test::loadDataCloud("/pcl/milk_cartoon_all_small_clorox.pcd"));
    LccpParams full;
    full.ground_sample_points = 0;
    const LccpParams sampled;
    REQUIRE(sampled.ground_sample_points > 0);
    for (const auto& [name, cloud] : clouds) {
        const smx::lccp::GroundPlane a = LccpSegmenter(full).groundPlane(cloud);
        const smx::lccp::GroundPlane b = LccpSegmenter(sampled).groundPlane(cloud);
        REQUIRE(a.found);
        REQUIRE(b.found);
        std::size_t differ = 0, finite = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i)
            differ += a.removed[i] != b.removed[i], finite += pcl::isFinite(cloud[i]);
        const double angle = angleDeg(a.plane, b.plane), offset = std::abs(a.plane[3] - b.plane[3]);
        const double fraction = double(differ) / double(finite);
        INFO(name << ": angle " << angle << " deg, offset " << offset * 1000 << " mm, ground of " << differ
                  << " points differs (" << 100 * fraction << " %)");
        // PCL's own fit moves by up to 0.23 deg, 1.6 mm and 1.06 % of milk_cartoon's points from one RANSAC seed to
        // another; the sampled fit measured 0.22 deg, 1.2 mm, 0.93 % there and <= 0.06 deg, 0.7 mm, 0.003 % on the
        // rendered scenes.
        CHECK(angle <= 0.5);
        CHECK(offset <= 0.003);
        CHECK(fraction <= 0.02);
        // One cloud twice: the same plane (the sample and the RANSAC seed are fixed).
        CHECK(LccpSegmenter(sampled).groundPlane(cloud).plane == b.plane);
    }
}

TEST_CASE("a plane with more points behind it than in front is not taken for the ground")
{
    // A floor 0.6 m below the camera (y down), a dense wall-like layer at z = 1.5 m in front of a crowd of
    // points behind it: the layer holds the most points within ground_distance, most of the rest is behind it.
    Cloud c;
    auto add = [&](float x, float y, float z) {
        pcl::PointXYZRGBA p;
        p.x = x, p.y = y, p.z = z, p.r = p.g = p.b = 128, p.a = 255;
        c.push_back(p);
    };
    // Floor 26 %, layer 36 %, crowd 39 % of the points; 60 % behind the layer, 4 % in front of it.
    for (int k = 0; k < 200; ++k)
        for (int j = 0; j < 133; ++j)
            add(-1.0f + 0.015f * float(j), 0.6f, 1.0f + 0.015f * float(k));
    for (int k = 0; k < 184; ++k)
        for (int j = 0; j < 200; ++j)
            add(-0.5f + 0.005f * float(j), -0.5f + 0.005f * float(k), 1.5f);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> ux(-1.0f, 1.0f), uy(-0.5f, 0.55f), uz(2.0f, 4.0f);
    for (int i = 0; i < 40000; ++i)
        add(ux(rng), uy(rng), uz(rng));
    c.width = static_cast<uint32_t>(c.size()), c.height = 1;
    const smx::lccp::GroundPlane g = LccpSegmenter().groundPlane(c);
    REQUIRE(g.found);
    CHECK(std::abs(g.plane[1]) > 0.999f); // the floor's normal is the camera's y axis
    CHECK(g.plane[3] == Approx(0.6).margin(0.005));
    LccpParams full;
    full.ground_sample_points = 0; // PCL's RANSAC has no such check: it takes the layer
    const smx::lccp::GroundPlane layer = LccpSegmenter(full).groundPlane(c);
    REQUIRE(layer.found);
    CHECK(std::abs(layer.plane[2]) > 0.999f);
}

TEST_CASE("points beyond max_depth get label 0 and the rest is segmented")
{
    const Cloud cloud = renderScene(320, 240);
    for (smx::lccp::Implementation impl : {smx::lccp::Implementation::Pcl, smx::lccp::Implementation::Organized}) {
        LccpParams p;
        p.max_depth = 0.95f;
        p.implementation = impl;
        const LccpResult r = LccpSegmenter(p).segment(cloud);
        checkConsistent(cloud, r);
        std::size_t far = 0, near = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!pcl::isFinite(cloud[i])) continue;
            if (cloud[i].z > p.max_depth) {
                ++far;
                CHECK(r.labels[i] == 0);
            } else {
                near += r.labels[i] != 0;
            }
        }
        CHECK(far > 1000);
        CHECK(near > 1000);
        CHECK(bigSegments(r, 300) >= 1);
    }
}

TEST_CASE("most supervoxels left as segments of their own give a warning with the fraction and the fix")
{
    // Points 2 cm apart: P1's 0.5 cm voxels never touch, every supervoxel is one voxel without a neighbour.
    Cloud sparse(60, 60);
    for (unsigned v = 0; v < 60; ++v)
        for (unsigned u = 0; u < 60; ++u)
            sparse.at(u, v).x = 0.02f * u - 0.6f, sparse.at(u, v).y = 0.02f * v - 0.6f, sparse.at(u, v).z = 2.0f;
    for (smx::lccp::Implementation impl : {smx::lccp::Implementation::Pcl, smx::lccp::Implementation::Organized}) {
        CAPTURE(smx::lccp::implementationName(impl));
        LccpParams p;
        p.implementation = impl;
        const LccpResult r = LccpSegmenter(p).segment(sparse);
        checkConsistent(sparse, r);
        CHECK(r.supervoxels > 1000);
        CHECK_THAT(r.warning, Catch::Contains(" supervoxels (") && Catch::Contains(" %) are segments of their own"));
        const std::size_t at = r.warning.find(" supervoxels (");
        REQUIRE(at != std::string::npos);
        CHECK(std::stoi(r.warning.substr(at + 14)) > 50); // the fraction, in per cent
        CHECK_THAT(r.warning, Catch::Contains("use_single_camera_transform") && Catch::Contains("max_depth") &&
                                  Catch::Contains("voxel_resolution"));
        // Voxels larger than the spacing connect them: no warning.
        p.voxel_resolution = 0.03f, p.seed_resolution = 0.12f;
        const LccpResult coarse = LccpSegmenter(p).segment(sparse);
        CHECK(coarse.warning.empty());
        CHECK(coarse.segments.size() < 10);
    }
    // The two boxes scene: no warning either.
    CHECK(LccpSegmenter().segment(renderScene(320, 240)).warning.empty());
}
