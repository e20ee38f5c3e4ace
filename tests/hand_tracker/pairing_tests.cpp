// The HandTracker plugin in an in-process host pairs each image with the hand_fk of its stamp,
// whichever comes first and however late (issue 26): fed the same frames in order, forward kinematics
// first, and forward kinematics a second late, it publishes the same hands. Black images keep the hand
// out of view, so each output is the FK it was paired with (README: "FK's pose when the hand is not in view").
#include "../support/plugin_run.h"

#include <catch2/catch.hpp>

#include <vector>

namespace {

smx::msg::HandPose fk(int64_t stamp, double x)
{
    return smx::test::handPose(stamp, "camera", x, 0, 1.0);
}

} // namespace

TEST_CASE("plugin: each image is tracked with the hand_fk of its stamp, in order, reordered or a second late")
{
    smx::test::PluginRun run(SMX_HAND_TRACKER_PLUGIN, "hand_tracker_pairing",
                             smx::test::componentEntry("tracker", "HandTracker", "particles: 20, fk_wait_s: 60",
                                                       "image: /htp/image, hand_fk: /htp/hand_fk", "hand: /htp/hand"));
    auto* images = run.writer<smx::msg::Image>("/htp/image");
    auto* fks = run.writer<smx::msg::HandPose>("/htp/hand_fk");
    auto* hands = run.reader<smx::msg::HandPose>("/htp/hand");
    run.connect("tracker");

    // Three frames a phase (one phase per order), 100 ms apart; each frame's FK at its stamp, and a
    // distractor 50 ms after it.
    using smx::test::Order;
    int phase = 0;
    for (Order order : {Order::InOrder, Order::PartnersFirst, Order::PartnersLate}) {
        ++phase;
        const auto stamp = [&](int k) { return int64_t(phase) * 1000000000 + int64_t(k) * 100000000; };
        const auto x = [&](int k) { return 0.1 * k + 0.01 * phase; };
        smx::test::feed(
            order, 3,
            [&](int k) {
                smx::test::write(images,
                                 smx::test::image(stamp(k), "rgb8", 64, 48, std::vector<uint8_t>(3 * 64 * 48, 0)));
            },
            [&](int k) {
                smx::test::write(fks, fk(stamp(k), x(k)));
                smx::test::write(fks, fk(stamp(k) + 50000000, 9.0));
            });
        const auto out = smx::test::take<smx::msg::HandPose>(hands, 3);
        REQUIRE(out.size() == 3);
        for (int k = 1; k <= 3; ++k) {
            CHECK(out[size_t(k - 1)].header().stamp_ns() == stamp(k));
            CHECK(out[size_t(k - 1)].palm().position().x() == Approx(x(k)));
        }
    }
    CHECK(run.state("tracker") == smx::State::Connected);
}
