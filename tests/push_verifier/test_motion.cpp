// Motion estimation by ICP on the combined distance, and verification (sections IV-A, IV-B).
#include "scene.h"

#include <smx/push_verifier/initial_poses.h>
#include <smx/push_verifier/motion.h>

#include <catch2/catch.hpp>

using namespace smx::push_verifier;
using namespace smx::push_verifier::testing;

namespace {

// A textured box (two colours) so that colour helps the match, as in the paper.
std::vector<Box> box(int x, int y)
{
    return {{x, y, x + 6, y + 12, 0.06f, 200, 40, 40}, {x + 6, y, x + 12, y + 12, 0.06f, 40, 40, 200}};
}

// px pixels of the 100-px-wide table scenes along x, in metres (the table at z = 0.94 m).
float metresOf(int px)
{
    return float(px) * 0.94f / 100.0f;
}

// A push guess: `metres` along x.
Eigen::Isometry3f alongX(float metres)
{
    Eigen::Isometry3f guess = Eigen::Isometry3f::Identity();
    guess.translate(Eigen::Vector3f(metres, 0, 0));
    return guess;
}

// The change between two scenes without a camera shift to compensate.
ChangeResult changeWithoutShift(const RgbdCloud& before, const RgbdCloud& after)
{
    ChangeParams cp;
    cp.maxShiftPx = 0;
    return detectChange(before, after, cp);
}

}  // namespace

TEST_CASE("ICP from the push direction finds a box moved beyond the correspondence radius")
{
    const RgbdCloud before = tableScene(100, 60, box(20, 20));
    const RgbdCloud after = tableScene(100, 60, box(35, 20));  // 15 px = 0.141 m at z = 0.94 m
    const Hypothesis h = pixels(before, 1, 20, 20, 32, 32);
    MotionParams p;
    const float dx = metresOf(15);
    // From the original pose alone ICP cannot reach it (5 cm radius); from the push direction it does.
    const Eigen::Isometry3f guess = alongX(0.12f);
    const MotionEstimate m = estimateMotion(before, h, after, {guess}, p);
    // Within one pixel (9.4 mm): point-to-point ICP on a regular pixel grid may stop a pixel short.
    CHECK(m.transform.translation().x() == Approx(dx).margin(0.0095));
    CHECK(std::abs(m.transform.translation().y()) < 0.005);
    CHECK(m.meanDistance < 0.005);
    CHECK(m.motion == Approx(dx).margin(0.0095));
}

TEST_CASE("a moved hypothesis is accepted, verified in the new cloud and extended to the whole object")
{
    const RgbdCloud before = tableScene(100, 60, box(20, 20));
    const RgbdCloud after = tableScene(100, 60, box(35, 20));
    const ChangeResult change = detectChange(before, after);
    // The initial hypothesis covers two thirds of the box plus a strip of table.
    Hypothesis h = pixels(before, 1, 20, 20, 28, 32);
    const Hypothesis table = pixels(before, 2, 20, 33, 28, 36);
    h.points.insert(h.points.end(), table.points.begin(), table.points.end());
    const Eigen::Isometry3f guess = alongX(0.12f);
    const Verification v = verify(before, h, after, change, {guess}, MotionParams{});
    INFO(v.reason);
    REQUIRE(v.accepted);
    // The table strip is not verified: it did not change.
    for (uint32_t j : v.verified) CHECK(after.xyz[3 * j + 2] < 0.95f);
    // Most of the 96 box pixels of the hypothesis (a pixel-grid ICP may stop one column short).
    CHECK(v.verified.size() >= 64);
    // Extension: a band of changed box pixels next to the verified ones, nothing of the table.
    REQUIRE_FALSE(v.candidates.empty());
    for (uint32_t j : v.candidates) CHECK(after.xyz[3 * j + 2] < 0.95f);
    CHECK(v.next.points.size() == v.verified.size() + v.candidates.size());
    CHECK(v.next.points.size() <= 144);  // the whole box in the new cloud
}

TEST_CASE("a push that moved nothing is not accepted, and says so")
{
    const RgbdCloud scene = tableScene(100, 60, box(20, 20));
    const Hypothesis h = pixels(scene, 1, 20, 20, 32, 32);
    const Verification v = verify(scene, h, scene, detectChange(scene, scene), {}, MotionParams{});
    CHECK_FALSE(v.accepted);
    CHECK(v.reason == std::string("did not move"));
    CHECK(v.verified.empty());
}

TEST_CASE("a good match outside the changed regions is rejected")
{
    // The table moved under nothing: a hypothesis on plain table matches itself anywhere.
    const RgbdCloud before = tableScene(100, 60, box(20, 20));
    const RgbdCloud after = tableScene(100, 60, box(35, 20));
    const Hypothesis tablePatch = pixels(before, 3, 60, 40, 80, 55);
    const Eigen::Isometry3f guess = alongX(0.05f);
    MotionParams p;
    p.minMotion = 0.01f;
    const Verification v = verify(before, tablePatch, after, detectChange(before, after), {guess}, p);
    CHECK_FALSE(v.accepted);
}

TEST_CASE("points confirmed by an earlier push stay verified where the old and new place overlap")
{
    // A plain box moved by two thirds of its width: the overlapping third looks the same before and after.
    // A second box stays put, so the camera-shift search has something to hold on to.
    const Box still{70, 40, 80, 50, 0.05f, 40, 200, 40};
    const std::vector<Box> at20 = {{20, 20, 32, 32, 0.06f, 200, 40, 40}, still};
    const std::vector<Box> at26 = {{28, 20, 40, 32, 0.06f, 200, 40, 40}, still};
    const RgbdCloud before = tableScene(100, 60, at20);
    const RgbdCloud after = tableScene(100, 60, at26);
    const ChangeResult change = detectChange(before, after);
    Hypothesis h = pixels(before, 1, 20, 20, 32, 32);
    const Eigen::Isometry3f guess = alongX(metresOf(8));
    MotionParams p;
    p.minMotion = 0.03f;
    const Verification fresh = verify(before, h, after, change, {guess}, p);
    h.confirmed = h.points.size();
    const Verification known = verify(before, h, after, change, {guess}, p);
    INFO(fresh.reason << " / " << known.reason << " t=" << fresh.motion.transform.translation().transpose() << " mean " << fresh.motion.meanDistance);
    REQUIRE(fresh.accepted);
    REQUIRE(known.accepted);
    CHECK(known.verified.size() > fresh.verified.size());
    CHECK(known.next.confirmed == known.verified.size());
}

TEST_CASE("the extension covers a unicoloured box by colour, but neither the table nor a touching box of another colour")
{
    // A red box pushed 12 px right, by less than its width of 20, against a blue one; a large green box
    // stays put. Where the red box covers itself nothing changed, and that region is open at its top
    // and bottom edges, so only the colour reaches it.
    const Box blue{52, 20, 62, 32, 0.06f, 40, 40, 200}, still{64, 40, 95, 58, 0.05f, 40, 200, 40};
    const RgbdCloud before = tableScene(100, 60, {blue, still, {20, 20, 40, 32, 0.06f, 200, 40, 40}});
    const RgbdCloud after = tableScene(100, 60, {blue, still, {32, 20, 52, 32, 0.06f, 200, 40, 40}});
    const ChangeResult change = changeWithoutShift(before, after);
    const Hypothesis h = pixels(before, 1, 20, 20, 40, 32);
    const Eigen::Isometry3f guess = alongX(metresOf(12));
    MotionParams p;
    p.tableUp = Eigen::Vector3f(0, 0, -1);  // the table at z = 1 m, seen from above
    p.tablePoint = Eigen::Vector3f(0, 0, 1);
    const Verification v = verify(before, h, after, change, {guess}, p);
    INFO(v.reason);
    REQUIRE(v.accepted);
    size_t onRed = 0;
    for (uint32_t j : v.next.points) {
        const int x = int(j % after.width), y = int(j / after.width);
        const bool red = x >= 32 && x < 52 && y >= 20 && y < 32;
        CHECK(red);  // not the table, not the blue box
        onRed += red;
    }
    CHECK(onRed >= 220);  // of the red box's 240 pixels in the new cloud

    MotionParams noColour = p;
    noColour.extensionColorDistance = 0;
    const Verification byChangeOnly = verify(before, h, after, change, {guess}, noColour);
    REQUIRE(byChangeOnly.accepted);
    CHECK(byChangeOnly.next.points.size() <= 13 * 12);  // the 12 new columns, a column more at most
}

TEST_CASE("regions of similar colour histogram give the initial pose where the object went (section IV-A)")
{
    // The two-coloured box went 60 px (56 cm) to the right; a green box stays put. From the original
    // pose ICP does not find it; from the histogram region it does.
    const Box still{40, 44, 60, 58, 0.05f, 40, 200, 40};
    auto scene = [&](int x) {
        auto boxes = box(x, 10);
        boxes.push_back(still);
        return tableScene(100, 60, boxes);
    };
    const RgbdCloud before = scene(10), after = scene(70);
    const ChangeResult change = detectChange(before, after);
    const Hypothesis h = pixels(before, 1, 10, 10, 22, 22);
    const std::vector<Eigen::Isometry3f> guesses = colourHistogramGuesses(before, h, after, change);
    REQUIRE_FALSE(guesses.empty());
    const float dx = metresOf(60);
    CHECK(guesses.front().translation().x() == Approx(dx).margin(0.03f));  // the best region first
    CHECK(std::abs(guesses.front().translation().y()) < 0.03f);
    // The green box, the table and the old place (table now) are not similar to the red and blue box.
    CHECK(guesses.size() <= HistogramGuessParams{}.maxGuesses);

    const Verification fromOriginal = verify(before, h, after, change, {}, MotionParams{});
    CHECK_FALSE(fromOriginal.accepted);
    const Verification fromHistogram = verify(before, h, after, change, guesses, MotionParams{});
    INFO(fromHistogram.reason);
    REQUIRE(fromHistogram.accepted);
    CHECK(fromHistogram.motion.transform.translation().x() == Approx(dx).margin(0.0095));
    CHECK(fromHistogram.verified.size() >= 100);  // of 144

    // Nothing of the hypothesis's colours in the changed region: no guess.
    const RgbdCloud gone = tableScene(100, 60, {still});
    CHECK(colourHistogramGuesses(before, h, gone, detectChange(before, gone)).empty());
}

TEST_CASE("candidates must have moved with the object: a touching neighbour that moved otherwise is mostly left out")
{
    // The red box went 8 px right; the blue box it touches afterwards went 8 px right and 6 px up.
    // Taken back by the red box's motion, the blue box's upper rows land where the cloud before saw
    // table: they cannot have moved with the red box.
    const Box still{64, 42, 95, 58, 0.05f, 40, 200, 40};
    const RgbdCloud before = tableScene(100, 60, {still, {20, 20, 32, 32, 0.06f, 200, 40, 40}, {32, 26, 44, 38, 0.06f, 40, 40, 200}});
    const RgbdCloud after = tableScene(100, 60, {still, {28, 20, 40, 32, 0.06f, 200, 40, 40}, {40, 20, 52, 32, 0.06f, 40, 40, 200}});
    const ChangeResult change = changeWithoutShift(before, after);
    const Hypothesis h = pixels(before, 1, 20, 20, 32, 32);
    const Eigen::Isometry3f guess = alongX(metresOf(8));
    // Candidates on the blue box's upper rows (20..23; 24 and 25 are within a pixel of the window).
    auto upperBlue = [&](bool backCheck) {
        MotionParams p;
        p.backCheck = backCheck;
        const Verification v = verify(before, h, after, change, {guess}, p);
        REQUIRE(v.accepted);
        size_t n = 0;
        for (uint32_t j : v.next.points) {
            const int x = int(j % after.width), y = int(j / after.width);
            n += x >= 40 && x < 52 && y >= 20 && y < 24;
        }
        return n;
    };
    CHECK(upperBlue(false) >= 20); // the change flood walks into the neighbour
    CHECK(upperBlue(true) == 0);
}
