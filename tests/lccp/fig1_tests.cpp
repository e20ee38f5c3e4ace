// The LCCP paper's Fig. 1 (deliverable section 2.1, Fig. 2.1 A): two wooden cubes assembled as an L
// stay one segment, assembled as a step they split into two. Rendered by the TabletopSimulator with
// its Kinect-like noise, segmented with P1 and ground-plane removal as in the main scenario.
#include <smx/lccp/lccp_segmenter.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <catch2/catch.hpp>

#include <map>
#include <string>

namespace sim = smx::simulator;
using smx::lccp::LccpParams;

namespace {


// Segments of which more than half the points lie on ground-truth object 1.
int segmentsOnObject(const std::string& sceneFile, uint64_t seed, int refinement)
{
    sim::World world(sim::loadScene(std::string(SMX_SOURCE_DIR) + "/config/scenes/" + sceneFile));
    world.settle(5.0);
    const sim::RenderedCloud frame = sim::Renderer(sim::Camera(), sim::seededNoise(seed)).render(world);

    LccpParams p = LccpParams::preset(smx::lccp::Preset::P1);
    p.remove_ground_plane = true;
    p.supervoxel_refinement = refinement;
    const auto r = smx::lccp::LccpSegmenter(p).segment(sim::toPcl(frame));
    std::map<uint32_t, std::pair<size_t, size_t>> count; // label -> (on object 1, total)
    for (size_t i = 0; i < r.labels.size(); ++i) {
        if (r.labels[i] == 0) continue;
        auto& c = count[r.labels[i]];
        ++c.second;
        if (frame.labels[i] == 1) ++c.first;
    }
    int n = 0;
    for (const auto& [label, c] : count) n += 2 * c.first > c.second ? 1 : 0;
    return n;
}

} // namespace

TEST_CASE("Fig. 1: the step of two boxes splits into 2 segments, the L stays 1 (P1, seeds 1-3)")
{
    const int refinement = LccpParams{}.supervoxel_refinement;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed, refinement);
        CHECK(segmentsOnObject("step.yaml", seed, refinement) == 2);
        CHECK(segmentsOnObject("l_shape.yaml", seed, refinement) == 1);
    }
}

TEST_CASE("Fig. 1: without supervoxel refinement the step's concave crease becomes a segment of its own")
{
    // Documents why LccpParams refines by default: seed 1 gives 3 segments without it.
    CHECK(segmentsOnObject("step.yaml", 1, 0) == 3);
}
