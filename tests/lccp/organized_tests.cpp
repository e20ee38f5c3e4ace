// The organized supervoxel implementation (Implementation::Organized) against PCL's (the reference): the
// same segment counts on the synthetic scenes, degenerate clouds, the real Kinect cloud, and a weighted
// overlap (appendix B, eq. 6) of at least 0.95 with PCL's labels.
#include "lccp_support.h"

#include <smx/evaluator/measures.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/lccp/organized_supervoxels.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>

namespace sim = smx::simulator;
using smx::lccp::Implementation;
using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using smx::lccp::LccpSegmenter;
using Cloud = smx::test::LccpCloud;
using smx::test::checkConsistent;

namespace {

LccpParams params(Implementation impl, bool ground = true)
{
    LccpParams p = LccpParams::preset(smx::lccp::Preset::P1);
    p.remove_ground_plane = ground;
    p.implementation = impl;
    return p;
}

// A scene of config/scenes rendered as in the main scenario (Kinect-like noise, camera at (0, -0.7, 0.7)).
sim::RenderedCloud render(const std::string& sceneFile, uint64_t seed)
{
    sim::World world(sim::loadScene(std::string(SMX_SOURCE_DIR) + "/config/scenes/" + sceneFile));
    world.settle(5.0);
    return sim::Renderer(sim::Camera(), sim::seededNoise(seed)).render(world);
}

// Segments of which more than half the points lie on ground-truth object `object`.
int segmentsOn(const sim::RenderedCloud& frame, const LccpResult& r, uint32_t object)
{
    std::map<uint32_t, std::pair<size_t, size_t>> count; // label -> (on object, total)
    for (size_t i = 0; i < r.labels.size(); ++i) {
        if (r.labels[i] == 0) continue;
        auto& c = count[r.labels[i]];
        ++c.second;
        if (frame.labels[i] == object) ++c.first;
    }
    int n = 0;
    for (const auto& [label, c] : count)
        n += 2 * c.first > c.second ? 1 : 0;
    return n;
}

double overlapWithPcl(const LccpResult& pcl, const LccpResult& organized)
{
    return smx::evaluator::evaluateSegmentation(pcl.labels, organized.labels).wov;
}

} // namespace

TEST_CASE("organized: implementation names parse and a bad name is an error naming the choices")
{
    CHECK(smx::lccp::parseImplementation("pcl") == Implementation::Pcl);
    CHECK(smx::lccp::parseImplementation("organized") == Implementation::Organized);
    CHECK(std::string(smx::lccp::implementationName(Implementation::Organized)) == "organized");
    CHECK_THROWS_WITH(smx::lccp::parseImplementation("fast"), Catch::Contains("pcl, organized"));
    CHECK(LccpParams().implementation == Implementation::Pcl);
}

TEST_CASE("organized: the Fig. 1 step splits into 2 segments and the L stays 1 as with PCL (seeds 1-3)")
{
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        for (const char* scene : {"step.yaml", "l_shape.yaml"}) {
            const sim::RenderedCloud frame = render(scene, seed);
            const Cloud cloud = sim::toPcl(frame);
            const LccpResult ref = LccpSegmenter(params(Implementation::Pcl)).segment(cloud);
            const LccpResult org = LccpSegmenter(params(Implementation::Organized)).segment(cloud);
            CAPTURE(seed, scene, org.warning);
            checkConsistent(cloud, org);
            CHECK(segmentsOn(frame, org, 1) == segmentsOn(frame, ref, 1));
            CHECK(segmentsOn(frame, org, 1) == (std::string(scene) == "step.yaml" ? 2 : 1));
            const double wov = overlapWithPcl(ref, org);
            WARN(scene << " seed " << seed << ": weighted overlap with PCL " << wov << ", segments "
                       << org.segments.size() << " (PCL " << ref.segments.size() << "), supervoxels " << org.supervoxels
                       << " (PCL " << ref.supervoxels << ")");
            CHECK(wov >= 0.95);
        }
    }
}

TEST_CASE("organized: an unorganized cloud is segmented like the organized one")
{
    const sim::RenderedCloud frame = render("step.yaml", 1);
    const Cloud organized = sim::toPcl(frame);
    const Cloud cloud = smx::test::unorganized(organized);
    const LccpResult a = LccpSegmenter(params(Implementation::Organized)).segment(organized);
    const LccpResult b = LccpSegmenter(params(Implementation::Organized)).segment(cloud);
    checkConsistent(cloud, b);
    CHECK(b.warning == a.warning);
    CHECK(b.segments.size() >= 2);
}

TEST_CASE("organized: one and two threads give the same labels")
{
    const Cloud cloud = sim::toPcl(render("step.yaml", 2));
    LccpParams one = params(Implementation::Organized);
    one.threads = 1;
    const LccpResult a = LccpSegmenter(one).segment(cloud);
    const LccpResult b = LccpSegmenter(params(Implementation::Organized)).segment(cloud);
    CHECK(a.labels == b.labels);
}

// (Empty, all-NaN, tiny and plane-only clouds: lccp_tests.cpp's degenerate-cloud test, for both.)
TEST_CASE("organized: a plane alone without ground removal is segmented as PCL's")
{
    Cloud c(100, 100);
    for (unsigned v = 0; v < 100; ++v)
        for (unsigned u = 0; u < 100; ++u)
            c.at(u, v).x = u * 0.01f, c.at(u, v).y = v * 0.01f, c.at(u, v).z = 1;
    for (bool camera : {false, true}) {
        CAPTURE(camera);
        LccpParams q = params(Implementation::Organized, false);
        q.use_single_camera_transform = camera;
        const LccpResult r = LccpSegmenter(q).segment(c);
        checkConsistent(c, r);
        q.implementation = Implementation::Pcl;
        const LccpResult ref = LccpSegmenter(q).segment(c);
        CHECK(r.segments.size() == ref.segments.size());
        CHECK(overlapWithPcl(ref, r) >= 0.95);
    }
}

TEST_CASE("organized: milk_cartoon_all_small_clorox.pcd matches PCL's segmentation")
{
    const Cloud cloud = smx::test::loadDataCloud("/pcl/milk_cartoon_all_small_clorox.pcd");
    const auto big = [](const LccpResult& r) { return smx::test::bigSegments(r, 2000); };
    for (bool camera : {false, true}) {
        LccpParams pp = params(Implementation::Pcl), po = params(Implementation::Organized);
        pp.use_single_camera_transform = po.use_single_camera_transform = camera;
        const LccpResult ref = LccpSegmenter(pp).segment(cloud);
        const LccpResult org = LccpSegmenter(po).segment(cloud);
        checkConsistent(cloud, org);
        const double wov = overlapWithPcl(ref, org);
        WARN("milk_cartoon single_camera_transform="
             << camera << ": weighted overlap with PCL " << wov << ", segments >= 2000 points " << big(org) << " (PCL "
             << big(ref) << "), supervoxels " << org.supervoxels << " (PCL " << ref.supervoxels << ")");
        CHECK(big(org) == big(ref));
        CHECK(wov >= 0.95);
    }
}

TEST_CASE("organized: with the single camera transform the step matches PCL's segmentation")
{
    const Cloud cloud = sim::toPcl(render("step.yaml", 1));
    LccpParams pp = params(Implementation::Pcl), po = params(Implementation::Organized);
    pp.use_single_camera_transform = po.use_single_camera_transform = true;
    const LccpResult ref = LccpSegmenter(pp).segment(cloud);
    const LccpResult org = LccpSegmenter(po).segment(cloud);
    checkConsistent(cloud, org);
    CHECK(org.segments.size() == ref.segments.size());
    CHECK(overlapWithPcl(ref, org) >= 0.95);
}

TEST_CASE("organized: preset P2 (seed support check on) matches PCL's segmentation")
{
    std::vector<std::pair<std::string, Cloud>> clouds;
    clouds.emplace_back("clutter", sim::toPcl(render("clutter.yaml", 1)));
    const std::string path = smx::test::dataFile("/pcl/milk_cartoon_all_small_clorox.pcd");
    if (std::filesystem::exists(path)) clouds.emplace_back("milk_cartoon", smx::test::loadCloud(path));
    for (const auto& [name, cloud] : clouds) {
        LccpParams pp = LccpParams::preset(smx::lccp::Preset::P2);
        pp.remove_ground_plane = true;
        LccpParams po = pp;
        po.implementation = Implementation::Organized;
        const LccpResult ref = LccpSegmenter(pp).segment(cloud);
        const LccpResult org = LccpSegmenter(po).segment(cloud);
        checkConsistent(cloud, org);
        const double wov = overlapWithPcl(ref, org);
        WARN(name << " P2: weighted overlap with PCL " << wov << ", segments " << org.segments.size() << " (PCL "
                  << ref.segments.size() << "), supervoxels " << org.supervoxels << " (PCL " << ref.supervoxels << ")");
        CHECK(wov >= 0.95);
    }
}
