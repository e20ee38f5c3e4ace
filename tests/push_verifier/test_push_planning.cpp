// Choosing the hypothesis to push and planning the push (section III-B).
#include "scene.h"

#include <smx/push_verifier/push_planning.h>

#include <catch2/catch.hpp>

using namespace smx::push_verifier;
using namespace smx::push_verifier::testing;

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
    // Low: half the box's height above its lowest point (here all points are on its top: at the top).
    CHECK(plan.contact.z() == Approx(0.95f).margin(0.002f));
    Hypothesis none;
    none.id = 9;
    CHECK_THROWS_WITH(planPush(c, none, p), Catch::Contains("hypothesis 9 has no valid points"));
}

TEST_CASE("a push hits a step-shaped object low, not over its low step, and an L from behind its bar")
{
    // Points of a step seen from the side, in a frame with up = +z: a low step (x 0..0.12, z 0..0.05)
    // and a high one on its back half (x 0.06..0.12, z 0.05..0.10); the push goes toward +x.
    RgbdCloud c;
    c.width = 0;
    c.height = 1;
    auto add = [&](float x, float y, float z) {
        c.xyz.insert(c.xyz.end(), {x, y, z});
        c.rgb.insert(c.rgb.end(), {200, 150, 100});
        ++c.width;
    };
    for (float y = -0.06f; y <= 0.06f; y += 0.01f) {
        for (float x = 0; x <= 0.12f; x += 0.01f) add(x, y, 0.05f);          // low top
        for (float z = 0; z <= 0.05f; z += 0.01f) add(0, y, z);             // low front (-x)
        for (float x = 0.06f; x <= 0.12f; x += 0.01f) add(x, y, 0.10f);     // high top
        for (float z = 0.05f; z <= 0.10f; z += 0.01f) add(0.06f, y, z);     // riser
    }
    Hypothesis h;
    h.id = 1;
    for (uint32_t i = 0; i < c.width; ++i) h.points.push_back(i);
    PushParams p;
    p.up = Eigen::Vector3f(0, 0, 1);
    p.pushTarget = Eigen::Vector3f(1, 0, 0);
    const PushPlan plan = planPush(c, h, p);
    CHECK(plan.direction.x() == Approx(1.0f).margin(1e-4f));
    CHECK(plan.contact.x() == Approx(-0.03f).margin(1e-4f));  // behind the front (x = 0)
    CHECK(plan.contact.z() == Approx(0.03f).margin(1e-4f));   // 3 cm above the bottom: into the low step
    CHECK(plan.contact.z() < 0.05f);

    // An L in top view: a bar along x (x 0..0.16, y 0..0.02) and a leg at its end reaching back
    // (x 0.14..0.16, y 0.02..0.10). Pushed toward -y, the push line through the centroid (x about
    // 0.1) passes beside the leg: the back is the bar's, not the leg's 8 cm further back.
    RgbdCloud l;
    l.width = 0;
    l.height = 1;
    auto addL = [&](float x, float y) {
        l.xyz.insert(l.xyz.end(), {x, y, 0.02f});
        l.rgb.insert(l.rgb.end(), {200, 150, 100});
        ++l.width;
    };
    for (float x = 0; x <= 0.1601f; x += 0.005f)
        for (float y = 0; y <= 0.0201f; y += 0.005f) addL(x, y);
    for (float x = 0.14f; x <= 0.1601f; x += 0.005f)
        for (float y = 0.025f; y <= 0.1001f; y += 0.005f) addL(x, y);
    Hypothesis hl;
    hl.id = 2;
    for (uint32_t i = 0; i < l.width; ++i) hl.points.push_back(i);
    p.pushTarget = Eigen::Vector3f(0.1f, -1, 0);
    const PushPlan lPlan = planPush(l, hl, p);
    CHECK(lPlan.direction.y() == Approx(-1.0f).margin(0.01f));
    CHECK(lPlan.contact.y() == Approx(0.02f + 0.03f).margin(0.003f));
    p.lateralBand = 1.0f;  // every point counts: the contact would be behind the leg
    CHECK(planPush(l, hl, p).contact.y() == Approx(0.10f + 0.03f).margin(0.003f));
}
