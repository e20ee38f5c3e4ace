// A room-scale Kinect frame (data/pcl/five_people.pcd: five people walking down a corridor, 1.5-10 m): the
// room settings of components/lccp/README.md give a few large segments; P1's 0.5 cm voxels warn.
#include "lccp_support.h"

#include <smx/evaluator/measures.h>
#include <smx/lccp/lccp_segmenter.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

using smx::lccp::Implementation;
using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using smx::lccp::LccpSegmenter;
using Cloud = smx::test::LccpCloud;

namespace {

Cloud loadFivePeople()
{
    const Cloud cloud = smx::test::loadDataCloud("/pcl/five_people.pcd");
    REQUIRE(cloud.width == 640);
    REQUIRE(cloud.height == 480);
    return cloud;
}

// The room settings (components/lccp/README.md): Tab. II's P2 seeds, voxels of 1.5 cm at 1 m growing with the
// depth (single camera transform), nothing beyond 5 m, the ground plane removed.
LccpParams roomSettings(Implementation impl)
{
    LccpParams p = LccpParams::roomScale();
    p.implementation = impl;
    return p;
}

std::vector<uint32_t> sizesLargestFirst(const LccpResult& r)
{
    std::vector<uint32_t> s;
    for (const auto& seg : r.segments)
        s.push_back(seg.points);
    std::sort(s.rbegin(), s.rend());
    return s;
}

} // namespace

TEST_CASE("five_people.pcd with the room settings: the floor removed, a few large segments hold the room")
{
    const Cloud cloud = loadFivePeople();
    for (Implementation impl : {Implementation::Pcl, Implementation::Organized}) {
        CAPTURE(smx::lccp::implementationName(impl));
        const LccpParams p = roomSettings(impl);
        const LccpResult r = LccpSegmenter(p).segment(cloud);
        INFO("warning: " << r.warning);
        CHECK(r.warning.empty());
        // The ground plane is the floor, 1.2-1.5 m below the camera (normal along the camera's y axis), not the
        // plane through the nearest people's backs that PCL's RANSAC with seed 12345 fits on every point.
        REQUIRE(r.ground_found);
        CHECK(std::abs(r.ground_plane[1]) > 0.95f);
        CHECK(r.ground_plane[3] > 1.1f);
        CHECK(r.ground_plane[3] < 1.6f);
        std::size_t within = 0, labeled = 0;
        for (std::size_t i = 0; i < cloud.size(); ++i) {
            if (!pcl::isFinite(cloud[i])) continue;
            if (cloud[i].z > p.max_depth) {
                CHECK(r.labels[i] == 0);
                continue;
            }
            ++within;
            labeled += r.labels[i] != 0;
        }
        // Everything within 5 m that is not ground is in a segment.
        CHECK(double(labeled) >= 0.95 * double(within - r.ground_points));
        const std::vector<uint32_t> sizes = sizesLargestFirst(r);
        std::size_t cover80 = 0, acc = 0;
        while (cover80 < sizes.size() && double(acc) < 0.8 * double(labeled))
            acc += sizes[cover80++];
        const auto big = std::size_t(std::count_if(sizes.begin(), sizes.end(), [](uint32_t s) { return s >= 500; }));
        std::size_t inBig = 0;
        for (uint32_t s : sizes)
            if (s >= 500) inBig += s;
        std::size_t top5 = 0;
        for (std::size_t k = 0; k < 5 && k < sizes.size(); ++k)
            top5 += sizes[k];
        INFO(r.segments.size() << " segments, " << cover80 << " hold 80 % of the " << labeled << " labeled points, "
                               << big << " of >= 500 points hold " << double(inBig) / double(labeled)
                               << ", the largest 5 " << double(top5) / double(labeled));
        // Measured (pcl and organized): 104 segments, 20 hold 80 %, 46-47 of >= 500 points hold 96.5 %, the
        // largest 5 52 %. P1 gave 30287 segments, 1961 holding 80 %.
        CHECK(cover80 <= 35);
        CHECK(big >= 25);
        CHECK(big <= 80);
        CHECK(double(inBig) >= 0.85 * double(labeled));
        CHECK(double(top5) >= 0.35 * double(labeled));
    }
}

TEST_CASE("five_people.pcd with P1 and ground removal (the issue's settings) warns of singleton supervoxels")
{
    const Cloud cloud = loadFivePeople();
    LccpParams p = LccpParams::preset(smx::lccp::Preset::P1);
    p.remove_ground_plane = true;
    p.implementation = Implementation::Organized; // the same supervoxels as PCL's, twice as fast
    const LccpResult r = LccpSegmenter(p).segment(cloud);
    CHECK(r.segments.size() > 10000);
    CHECK_THAT(r.warning,
               Catch::Contains(" %) are segments of their own") && Catch::Contains("use_single_camera_transform"));
    const std::size_t at = r.warning.find(" supervoxels (");
    REQUIRE(at != std::string::npos);
    CHECK(std::stoi(r.warning.substr(at + 14)) > 50); // measured 69 %
}

TEST_CASE("organized: five_people.pcd with the room settings (camera transform) matches PCL's segmentation")
{
    const Cloud cloud = loadFivePeople();
    const LccpResult ref = LccpSegmenter(roomSettings(Implementation::Pcl)).segment(cloud);
    const LccpResult org = LccpSegmenter(roomSettings(Implementation::Organized)).segment(cloud);
    const double wov = smx::evaluator::evaluateSegmentation(ref.labels, org.labels).wov;
    INFO("weighted overlap " << wov << ", supervoxels " << org.supervoxels << " (PCL " << ref.supervoxels
                             << "), segments " << org.segments.size() << " (PCL " << ref.segments.size() << ")");
    CHECK(wov >= 0.95); // measured 0.997, 653 against 654 supervoxels
    CHECK(org.ground_plane == ref.ground_plane);
}

TEST_CASE("one room frame segmented again, after other allocations, gets the same labels with either implementation")
{
    const Cloud cloud = loadFivePeople();
    for (Implementation impl : {Implementation::Pcl, Implementation::Organized}) {
        CAPTURE(smx::lccp::implementationName(impl));
        const LccpSegmenter segmenter(roomSettings(impl));
        const LccpResult first = segmenter.segment(cloud);
        // PCL's LCCP keeps its supervoxel graph in a boost::adjacency_list<setS, setS>: vertices in the order of
        // their addresses, which the noise filter (appendix A.4) merged in. Other allocations in between changed
        // that order: the organized implementation's labels differed on 4924-16366 points from run to run.
        for (int round = 1; round <= 4; ++round) {
            std::vector<std::vector<char>> heap;
            for (int i = 0; i < 1000 * round; ++i)
                heap.emplace_back(40 + i % 200);
            const LccpResult again = segmenter.segment(cloud);
            std::size_t differ = 0;
            for (std::size_t i = 0; i < cloud.size(); ++i)
                differ += again.labels[i] != first.labels[i];
            CAPTURE(round);
            CHECK(differ == 0);
        }
    }
}

TEST_CASE("room scale: the room settings are P2's seeds with 1.5 cm depth-dependent voxels, 5 m, ground removed")
{
    const LccpParams p = LccpParams::roomScale();
    const LccpParams p2 = LccpParams::preset(smx::lccp::Preset::P2);
    CHECK(p.seed_resolution == p2.seed_resolution);
    CHECK(p.n_filter == p2.n_filter);
    CHECK(p.voxel_resolution == 0.015f);
    CHECK(p.use_single_camera_transform);
    CHECK(p.max_depth == 5.0f);
    CHECK(p.remove_ground_plane);
    CHECK(p.concavity_tolerance_deg == LccpParams{}.concavity_tolerance_deg);
}

TEST_CASE("room scale: the median depth tells the room frame from the table tops (LccpSegmenter scale: auto)")
{
    Cloud c;
    c.width = 5;
    c.height = 1;
    for (float z : {1.0f, std::numeric_limits<float>::quiet_NaN(), 3.0f, 2.0f, 0.0f}) {
        pcl::PointXYZRGBA p;
        p.x = p.y = 0;
        p.z = z;
        c.push_back(p);
    }
    c.width = 5;
    CHECK(smx::lccp::medianDepth(c, 1) == 2.0f);  // 1, 2, 3: NaN and 0 (no depth) left out
    CHECK(smx::lccp::medianDepth(Cloud{}) == 0.0f);
    // The plugin's room_depth (2 m) between them: five_people beyond, the table tops of the tests within.
    CHECK(smx::lccp::medianDepth(loadFivePeople()) > 2.0f);
    for (const char* f : {"/pcl/milk_cartoon_all_small_clorox.pcd", "/osd/learn0.pcd", "/osd/learn20.pcd",
                          "/osd/learn40.pcd"}) {
        const std::string path = smx::test::dataFile(f);
        INFO(path);
        REQUIRE(std::filesystem::exists(path));
        CHECK(smx::lccp::medianDepth(smx::test::loadCloud(path)) < 1.5f);
    }
}
