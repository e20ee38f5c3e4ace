// The GraspExecutor plugin in an in-process host pairs a collision with the hand pose of its stamp and
// a motion's end with the hand pose of its time, whichever comes first and however late (issue 26): in
// order, hand poses first, and hand poses a second late, the retreat and the next approach are the same.
#include "../support/plugin_run.h"

#include <catch2/catch.hpp>

#include <fmt/format.h>

#include <string>
#include <vector>

namespace {

smx::msg::Pose pose(double x, double y, double z)
{
    smx::msg::Pose p;
    p.position().x(x), p.position().y(y), p.position().z(z);
    p.orientation().w(1.0);
    return p;
}

// A palm with two fingertips 2 cm behind it, 3 cm to either side.
smx::msg::HandPose hand(int64_t stamp, double x, double y, double z)
{
    smx::msg::HandPose h = smx::test::handPose(stamp, "world", x, y, z);
    for (double dy : {0.03, -0.03}) {
        smx::msg::Vector3 t;
        t.x(x - 0.02), t.y(y + dy), t.z(z);
        h.fingertips().push_back(t);
    }
    return h;
}

std::string where(const smx::msg::GraspCommand& c)
{
    const auto& a = c.pregrasp().position();
    const auto& b = c.grasp().position();
    return fmt::format("({:.4f} {:.4f} {:.4f}) -> ({:.4f} {:.4f} {:.4f})", a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
}

using smx::test::Order;

// A grasp, a collision during its approach, the end of the retreat: the retreat and the next approach.
std::vector<std::string> motions(Order order,
                                 const std::string& properties = "strategy: translation, pairing_wait_s: 60")
{
    smx::test::PluginRun run(
        SMX_GRASP_PLUGIN, "grasp_pairing",
        smx::test::componentEntry(
            "executor", "GraspExecutor", properties,
            "request: /gep/request, collision: /gep/collision, hand: /gep/hand, motion_result: /gep/motion_result",
            "motion: /gep/motion, correction: /gep/correction, outcome: /gep/outcome"));
    auto* requests = run.writer<smx::msg::GraspCommand>("/gep/request");
    auto* collisions = run.writer<smx::msg::CollisionEvent>("/gep/collision");
    auto* hands = run.writer<smx::msg::HandPose>("/gep/hand");
    auto* results = run.writer<smx::msg::GraspOutcome>("/gep/motion_result");
    auto* motionOut = run.reader<smx::msg::GraspCommand>("/gep/motion");
    run.connect("executor");

    smx::msg::GraspCommand request;
    request.pregrasp(pose(0.35, 0.0, 0.1));
    request.grasp(pose(0.2, 0.0, 0.1));
    request.speed(0.05);
    smx::test::write(requests, request);
    REQUIRE(smx::test::take<smx::msg::GraspCommand>(motionOut, 1).size() == 1); // the approach
    // Stamps after the approach began (its stamp is the executor's clock): a second ahead.
    const int64_t s = smx::msg::nowNs() + 1000000000, s2 = s + 200000000;
    smx::msg::CollisionEvent e;
    e.header().stamp_ns(s);
    e.collision(true);
    e.fingertip(0);
    smx::test::feed(
        order, 1, [&](int) { smx::test::write(collisions, e); },
        [&](int) {
            smx::test::write(hands, hand(s, 0.26, 0.0, 0.1));
            smx::test::write(hands, hand(s + 50000000, 0.5, 0.3, 0.3)); // a later one
        });
    const auto retreat = smx::test::take<smx::msg::GraspCommand>(motionOut, 1);
    REQUIRE(retreat.size() == 1);
    smx::msg::GraspOutcome end;
    end.header().stamp_ns(s2);
    end.command_seq(retreat[0].header().seq());
    end.reached(true);
    smx::test::feed(
        order, 1, [&](int) { smx::test::write(results, end); },
        [&](int) {
            smx::test::write(hands, hand(s2, 0.3, 0.01, 0.12));
            smx::test::write(hands, hand(s2 + 50000000, 0.5, 0.3, 0.3));
        });
    const auto approach = smx::test::take<smx::msg::GraspCommand>(motionOut, 1);
    REQUIRE(approach.size() == 1);
    CHECK(run.state("executor") == smx::State::Connected);
    return {where(retreat[0]), where(approach[0])};
}

} // namespace

TEST_CASE(
    "plugin: a collision and a motion end take the hand pose of their stamp, in order, hands first or a second late")
{
    const std::vector<std::string> inOrder = smx::test::sameInEveryOrder([](Order o) { return motions(o); });
    // The next approach starts where the hand was when the retreat ended (not at the later pose).
    CHECK(inOrder[1].rfind("(0.3000 0.0100 0.1200)", 0) == 0);
    // The retreat goes back from the palm at the collision: 2 cm back along the approach (+x here).
    CHECK(inOrder[0].rfind("(0.2800 0.0000 0.1000)", 0) == 0);
}

TEST_CASE("plugin: rotation_pivot_x turns the corrections about a point ahead of the palm")
{
    const std::vector<std::string> palm = motions(Order::InOrder, "strategy: rotation, pairing_wait_s: 60");
    const std::vector<std::string> ahead =
        motions(Order::InOrder, "strategy: rotation, rotation_pivot_x: 0.07, pairing_wait_s: 60");
    // Straight back first either way; then, with half the rotation, about the palm the palm stays on the line,
    // about a point 7 cm ahead it swings off it.
    CHECK(palm[0] == "(0.2800 0.0000 0.1000) -> (0.3000 0.0000 0.1000)");
    CHECK(ahead[0].rfind("(0.2800 0.0000 0.1000) -> ", 0) == 0);
    CHECK(ahead[0] != palm[0]);
}
