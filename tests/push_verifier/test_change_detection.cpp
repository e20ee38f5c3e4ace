// Change detection between the clouds before and after a push (section III-C).
#include "scene.h"

#include <smx/push_verifier/change_detection.h>

#include <catch2/catch.hpp>

using namespace smx::push_verifier;
using namespace smx::push_verifier::testing;

TEST_CASE("a box that moved changes its old and its new place, nothing else")
{
    const RgbdCloud before = tableScene(80, 60, {{10, 10, 20, 20, 0.05f, 200, 30, 30}});
    const RgbdCloud after = tableScene(80, 60, {{30, 10, 40, 20, 0.05f, 200, 30, 30}});
    const ChangeResult r = detectChange(before, after);
    CHECK(r.shiftX == 0);
    CHECK(r.shiftY == 0);
    // Old place and new place, in both clouds: 2 x 100 pixels each.
    CHECK(r.changedPointsBefore == 200);
    CHECK(r.changedPointsAfter == 200);
    CHECK(r.changedBefore[15 * 80 + 15] == 1);  // old place
    CHECK(r.changedBefore[15 * 80 + 35] == 1);  // new place
    CHECK(r.changedBefore[50 * 80 + 60] == 0);  // table
    CHECK(changedFraction(pixels(before, 1, 10, 10, 20, 20), r.changedBefore) == Approx(1.0));
    CHECK(changedFraction(pixels(before, 2, 50, 40, 60, 50), r.changedBefore) == Approx(0.0));
}

TEST_CASE("a camera shift of up to four pixels is compensated, not reported as change")
{
    const RgbdCloud before = tableScene(80, 60, {{10, 10, 20, 20, 0.05f, 200, 30, 30}});
    const RgbdCloud after = tableScene(80, 60, {{13, 8, 23, 18, 0.05f, 200, 30, 30}});  // whole view moved (+3, -2)
    const ChangeResult r = detectChange(before, after);
    CHECK(r.shiftX == 3);
    CHECK(r.shiftY == -2);
    // The table is uniform here, so only the box edges could differ; the box matches exactly.
    CHECK(r.changedPointsBefore == 0);
    CHECK_FALSE(r.anything());
}

TEST_CASE("nothing moved: nothing changed, a colour change alone counts")
{
    const RgbdCloud scene = tableScene(40, 30, {{5, 5, 15, 15, 0.05f, 200, 30, 30}});
    CHECK_FALSE(detectChange(scene, scene).anything());
    const RgbdCloud repainted = tableScene(40, 30, {{5, 5, 15, 15, 0.05f, 30, 30, 200}});
    CHECK(detectChange(scene, repainted).changedPointsBefore == 100);
}

TEST_CASE("a pixel that loses its measurement has changed, two missing ones have not")
{
    RgbdCloud before = tableScene(20, 20, {});
    RgbdCloud after = before;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int k = 0; k < 3; ++k) after.xyz[3 * 45 + k] = nan;  // lost in the new cloud
    for (int k = 0; k < 3; ++k) before.xyz[3 * 99 + k] = after.xyz[3 * 99 + k] = nan;
    const ChangeResult r = detectChange(before, after, ChangeParams{0});
    CHECK(r.changedPointsBefore == 1);
    CHECK(r.changedBefore[45] == 1);
    CHECK(r.changedAfter[45] == 0);  // no point there to be changed
    CHECK(r.changedBefore[99] == 0);
}

TEST_CASE("unorganized clouds: points without a close neighbour of the same colour have changed")
{
    RgbdCloud before = tableScene(30, 30, {{5, 5, 10, 10, 0.05f, 200, 30, 30}});
    RgbdCloud after = tableScene(30, 30, {{20, 5, 25, 10, 0.05f, 200, 30, 30}});
    before.height = after.height = 1;
    before.width = after.width = 900;
    const ChangeResult r = detectChange(before, after);
    CHECK(r.changedBefore[7 * 30 + 7] == 1);
    CHECK(r.changedBefore[20 * 30 + 20] == 0);
    CHECK(r.changedAfter[7 * 30 + 22] == 1);
    CHECK_FALSE(detectChange(before, before).anything());
}

TEST_CASE("malformed and mismatched clouds are rejected with their sizes")
{
    RgbdCloud a = tableScene(10, 10, {});
    RgbdCloud b = tableScene(12, 10, {});
    CHECK_THROWS_WITH(detectChange(a, b), Catch::Contains("different sizes (10x10 and 12x10)"));
    a.rgb.pop_back();
    CHECK_THROWS_WITH(detectChange(a, a), Catch::Contains("has 300 xyz values and 299 rgb values (expected 300 each)"));
    const RgbdCloud empty;
    CHECK_FALSE(detectChange(empty, empty).anything());
}

TEST_CASE("the inside of a unicoloured box that moved less than its size belongs to the changed region")
{
    // Moved 4 px diagonally: the 16x16 overlap looks the same before and after, but changed pixels
    // enclose it (section III-C: changed image regions). No camera-shift search here: with one
    // unicoloured box it would take part of the motion for a shift of the whole image.
    const RgbdCloud before = tableScene(80, 60, {{10, 10, 30, 30, 0.05f, 200, 30, 30}});
    const RgbdCloud after = tableScene(80, 60, {{14, 14, 34, 34, 0.05f, 200, 30, 30}});
    const size_t inside = 20 * 80 + 20, table = 50 * 80 + 40;
    ChangeParams p;
    p.maxShiftPx = 0;
    const ChangeResult filled = detectChange(before, after, p);
    CHECK(filled.changedBefore[inside] == 1);
    CHECK(filled.changedAfter[inside] == 1);
    CHECK(filled.appearedAfter[inside] == 1);
    CHECK(filled.changedAfter[table] == 0);
    CHECK(filled.changedPointsAfter == 20 * 20 + 2 * 4 * 20 - 4 * 4);  // both places, in the new cloud

    ChangeParams off = p;
    off.maxHolePixels = 0;
    const ChangeResult plain = detectChange(before, after, off);
    CHECK(plain.changedBefore[inside] == 0);
    CHECK(plain.changedAfter[inside] == 0);
    CHECK(plain.changedPointsAfter == filled.changedPointsAfter - 16 * 16);

    // Holes larger than maxHolePixels stay unchanged.
    ChangeParams small = p;
    small.maxHolePixels = 100;
    CHECK(detectChange(before, after, small).changedAfter[inside] == 0);
}
