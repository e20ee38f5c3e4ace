// Choosing the hypothesis to push and planning the push (section III-B).
#include "scene.h"

#include <smx/push/push_planning.h>

#include <catch2/catch.hpp>

using namespace smx::push;
using namespace smx::push::testing;

namespace {

SelectionParams selection()
{
    SelectionParams p;
    p.up = kUp;
    p.preferredPoint = {0.0f, 0.0f, 1.0f};
    p.minPoints = 50;
    return p;
}

}  // namespace

TEST_CASE("the eligible hypothesis closest to the preferred point is chosen")
{
    // Two boxes; a patch of table; a tiny box.
    const RgbdCloud c = tableScene(80, 60, {{5, 5, 15, 15, 0.05f, 200, 30, 30},
                                            {35, 25, 45, 35, 0.04f, 30, 200, 30},
                                            {70, 50, 73, 53, 0.05f, 30, 30, 200}});
    const std::vector<Hypothesis> hyps = {pixels(c, 1, 5, 5, 15, 15), pixels(c, 2, 35, 25, 45, 35),
                                          pixels(c, 3, 55, 5, 65, 15), pixels(c, 4, 70, 50, 73, 53)};
    const SelectionParams p = selection();
    CHECK(describeHypothesis(c, hyps[0], p).eligible);
    CHECK(describeHypothesis(c, hyps[2], p).reason == std::string("not higher than its surroundings"));
    CHECK(describeHypothesis(c, hyps[3], p).reason == std::string("too small"));
    auto chosen = chooseHypothesis(c, hyps, p);
    REQUIRE(chosen);
    CHECK(hyps[*chosen].id == 2);  // the central box
    auto next = chooseHypothesis(c, hyps, p, {2});
    REQUIRE(next);
    CHECK(hyps[*next].id == 1);
    CHECK_FALSE(chooseHypothesis(c, hyps, p, {1, 2}));
}

TEST_CASE("a push goes toward the target over the set distance, from the object's back")
{
    const RgbdCloud c = tableScene(80, 60, {{5, 25, 15, 35, 0.05f, 200, 30, 30}});
    const Hypothesis h = pixels(c, 1, 5, 25, 15, 35);
    PushParams p;
    p.up = kUp;
    p.pushTarget = {0.0f, 0.0f, 1.0f};  // image centre
    const PushPlan plan = planPush(c, h, p);
    CHECK(plan.direction.x() == Approx(1.0f).margin(0.05f));  // toward +x, the centre
    CHECK(std::abs(plan.direction.z()) < 1e-5f);             // parallel to the table
    CHECK(plan.distance == Approx(0.15f));                     // section III-B: 10-20 cm
    // Behind the box's left edge (x = (5 - 40) * 0.95 / 100 = -0.3325) by the approach distance.
    CHECK(plan.contact.x() == Approx(-0.3325f - 0.03f).margin(0.002f));
    Hypothesis none;
    none.id = 9;
    CHECK_THROWS_WITH(planPush(c, none, p), Catch::Contains("hypothesis 9 has no valid points"));
}
