// The HandTracker plugin in an in-process host pairs each image with the hand_fk of its stamp,
// whichever comes first and however late (issue 26): fed the same frames in order, forward kinematics
// first, and forward kinematics a second late, it publishes the same hands. Black images keep the hand
// out of view, so each output is the FK it was paired with (README: "FK's pose when the hand is not in view").
#include "../common/plugin_run.h"

#include <catch2/catch.hpp>

#include <thread>
#include <vector>

namespace {

smx::msg::Image blackImage(int64_t stamp)
{
    smx::msg::Image m;
    m.header().stamp_ns(stamp);
    m.header().frame_id("camera");
    m.width(64);
    m.height(48);
    m.encoding("rgb8");
    m.step(3 * 64);
    m.data(std::vector<uint8_t>(3 * 64 * 48, 0));
    return m;
}

smx::msg::HandPose fk(int64_t stamp, double x)
{
    smx::msg::HandPose h;
    h.header().stamp_ns(stamp);
    h.header().frame_id("camera");
    h.palm().position().x(x);
    h.palm().position().z(1.0);
    h.palm().orientation().w(1.0);
    return h;
}

} // namespace

TEST_CASE("plugin: each image is tracked with the hand_fk of its stamp, in order, reordered or a second late")
{
    smx::test::PluginRun run(SMX_HAND_TRACKER_PLUGIN, "hand_tracker_pairing",
                             "  - name: tracker\n"
                             "    type: HandTracker\n"
                             "    process: p\n"
                             "    properties: {particles: 20, fk_wait_s: 60}\n"
                             "    inputs: {image: /htp/image, hand_fk: /htp/hand_fk}\n"
                             "    outputs: {hand: /htp/hand}\n");
    auto* images = run.writer<smx::msg::Image>("/htp/image");
    auto* fks = run.writer<smx::msg::HandPose>("/htp/hand_fk");
    auto* hands = run.reader<smx::msg::HandPose>("/htp/hand");
    run.connect("tracker");

    // Three frames a phase, 100 ms apart; each frame's FK at its stamp, and a distractor 50 ms after it.
    const auto stamp = [](int phase, int k) { return int64_t(phase) * 1000000000 + int64_t(k) * 100000000; };
    const auto x = [](int phase, int k) { return 0.1 * k + 0.01 * phase; };
    const auto sendFk = [&](int phase, int k) {
        smx::test::write(fks, fk(stamp(phase, k), x(phase, k)));
        smx::test::write(fks, fk(stamp(phase, k) + 50000000, 9.0));
    };
    const auto check = [&](int phase) {
        const auto out = smx::test::take<smx::msg::HandPose>(hands, 3);
        REQUIRE(out.size() == 3);
        for (int k = 1; k <= 3; ++k) {
            CHECK(out[size_t(k - 1)].header().stamp_ns() == stamp(phase, k));
            CHECK(out[size_t(k - 1)].palm().position().x() == Approx(x(phase, k)));
        }
    };
    SECTION("in order, forward kinematics first, and forward kinematics a second late: the same hands")
    {
        for (int k = 1; k <= 3; ++k) {
            smx::test::write(images, blackImage(stamp(1, k)));
            sendFk(1, k);
        }
        check(1);
        for (int k = 1; k <= 3; ++k)
            sendFk(2, k);
        for (int k = 1; k <= 3; ++k)
            smx::test::write(images, blackImage(stamp(2, k)));
        check(2);
        for (int k = 1; k <= 3; ++k)
            smx::test::write(images, blackImage(stamp(3, k)));
        std::this_thread::sleep_for(std::chrono::seconds(1));
        for (int k = 1; k <= 3; ++k)
            sendFk(3, k);
        check(3);
        CHECK(run.state("tracker") == smx::State::Connected);
    }
}
