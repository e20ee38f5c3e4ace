// The CollisionDetector plugin in an in-process host pairs each image with the hand pose of its stamp
// and the object pose of its time, whichever comes first and however late (issue 26): the same frames
// fed in order, partners first, and partners a second late give the same events. The region in front
// of the hand in each event is where that image's hand puts it.
#include "../support/plugin_run.h"

#include <catch2/catch.hpp>

#include <chrono>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

int64_t stampOf(int k)
{
    return 1000000000 + int64_t(k) * 100000000;
}

// Texture, the same in every image (no flow).
smx::msg::Image image(int k)
{
    std::vector<uint8_t> px(64 * 48);
    for (size_t i = 0; i < px.size(); ++i)
        px[i] = uint8_t((i * 37 + (i / 64) * 11) % 251);
    return smx::test::image(stampOf(k), "mono8", 64, 48, px);
}

smx::msg::HandPose hand(int64_t stamp, double x)
{
    return smx::test::handPose(stamp, "camera", x, 0, 1.0);
}

smx::msg::ObjectPose object(int64_t stamp)
{
    smx::msg::ObjectPose o;
    o.header().stamp_ns(stamp);
    o.header().frame_id("camera");
    o.placement().position().z(1.0);
    o.placement().orientation().w(1.0);
    o.extent().x(0.05), o.extent().y(0.05), o.extent().z(0.05);
    return o;
}

using smx::test::Order;

// Four frames; the region of each event (the later image's hand) as "stamp:x,y,w,h".
std::vector<std::string> events(Order order)
{
    smx::test::PluginRun run(SMX_COLLISION_PLUGIN, "collision_pairing",
                             smx::test::componentEntry("detector", "CollisionDetector",
                                                       "fx: 50, fy: 50, cx: 31.5, cy: 23.5, region_size: 0.2, "
                                                       "pairing_wait_s: 60",
                                                       "image: /cdp/image, hand: /cdp/hand, object: /cdp/object",
                                                       "collision: /cdp/collision"));
    auto* images = run.writer<smx::msg::Image>("/cdp/image");
    auto* hands = run.writer<smx::msg::HandPose>("/cdp/hand");
    auto* objects = run.writer<smx::msg::ObjectPose>("/cdp/object");
    auto* out = run.reader<smx::msg::CollisionEvent>("/cdp/collision");
    run.connect("detector");
    smx::test::feed(
        order, 4, [&](int k) { smx::test::write(images, image(k)); },
        [&](int k) {
            smx::test::write(hands, hand(stampOf(k), -0.25 + 0.1 * k));
            smx::test::write(objects, object(stampOf(k)));
            smx::test::write(hands, hand(stampOf(k) + 50000000, 0.3)); // a distractor between the frames
        });
    const std::vector<std::string> got =
        smx::test::takeDescribed<smx::msg::CollisionEvent>(out, 3, [](const smx::msg::CollisionEvent& e) {
            return std::to_string(e.header().stamp_ns()) + ":" + std::to_string(e.region_x()) + "," +
                   std::to_string(e.region_y()) + "," + std::to_string(e.region_width()) + "," +
                   std::to_string(e.region_height());
        });
    CHECK(run.state("detector") == smx::State::Connected);
    return got;
}

} // namespace

TEST_CASE("plugin: each image takes the hand pose of its stamp, in order, partners first or a second late")
{
    const std::vector<std::string> inOrder = smx::test::sameInEveryOrder(events);
    REQUIRE(inOrder.size() == 3);
    CHECK(inOrder[0].rfind(std::to_string(stampOf(2)) + ":", 0) == 0);
    // Each image's own hand: the regions move along x with it (the distractor would put them all in one place).
    CHECK(inOrder[0] != inOrder[1]);
    CHECK(inOrder[1] != inOrder[2]);
}

namespace {

// A 64x48 depth image (32FC1, m): 1 m, and `patch` m more over the region in front of the hand of depthEvents.
smx::msg::Image depthImage(int k, float patch)
{
    std::vector<float> z(64 * 48, 1.0f);
    for (int y = 14; y < 34; ++y)
        for (int x = 25; x < 45; ++x)
            z[size_t(y * 64 + x)] += patch;
    std::vector<uint8_t> bytes(z.size() * sizeof(float));
    std::memcpy(bytes.data(), z.data(), bytes.size());
    return smx::test::image(stampOf(k), "32FC1", 64, 48, bytes);
}

// Three still images with their depth images; the object in front of the hand moves 1 cm away from the
// camera between the second and the third. The events' collision flags.
std::vector<std::string> depthEvents(bool depthCue)
{
    smx::test::PluginRun run(SMX_COLLISION_PLUGIN, "collision_depth",
                             smx::test::componentEntry("detector", "CollisionDetector",
                                                       std::string("fx: 50, fy: 50, cx: 31.5, cy: 23.5, scale: 1, "
                                                                   "region_size: 0.4, mask_margin_px: 0, depth_cue: ") +
                                                           (depthCue ? "true" : "false"),
                                                       "image: /cdd/image, hand: /cdd/hand, depth: /cdd/depth",
                                                       "collision: /cdd/collision"));
    auto* images = run.writer<smx::msg::Image>("/cdd/image");
    auto* depths = run.writer<smx::msg::Image>("/cdd/depth");
    auto* hands = run.writer<smx::msg::HandPose>("/cdd/hand");
    auto* out = run.reader<smx::msg::CollisionEvent>("/cdd/collision");
    run.connect("detector");
    for (int k = 1; k <= 3; ++k)
        smx::test::write(depths, depthImage(k, k == 3 ? 0.01f : 0.0f));
    std::this_thread::sleep_for(std::chrono::milliseconds(500)); // each image's depth is there before it
    for (int k = 1; k <= 3; ++k) {
        smx::test::write(hands, hand(stampOf(k), -0.1));
        smx::test::write(images, image(k));
    }
    return smx::test::takeDescribed<smx::msg::CollisionEvent>(
        out, 2, [](const smx::msg::CollisionEvent& e) { return e.collision() ? "collision" : "none"; });
}

} // namespace

TEST_CASE("plugin: with depth_cue the depth input's change in front of the hand is a collision (beyond the paper)")
{
    CHECK(depthEvents(true) == std::vector<std::string>{"none", "collision"});
    CHECK(depthEvents(false) == std::vector<std::string>{"none", "none"}); // the images do not change
}
