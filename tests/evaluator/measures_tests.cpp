// Measures on hand-made label arrays; every expected value is computed by hand in the comment above it.
#include <smx/evaluator/measures.h>

#include <catch2/catch.hpp>

#include <limits>
#include <optional>
#include <stdexcept>

using namespace smx::evaluator;

namespace {

Labels repeat(std::initializer_list<std::pair<Label, size_t>> runs)
{
    Labels out;
    for (const auto& [label, n] : runs)
        out.insert(out.end(), n, label);
    return out;
}

// The scores the hand computation above a test gives: WOv, tp, fn, fp, F_os, F_us; one left out ({})
// is not checked.
struct Expected
{
    std::optional<double> wov, tp, fn, fp, f_os, f_us;
};

void checkScores(const SegmentationScores& s, const Expected& e)
{
    const std::pair<const std::optional<double>&, double> scores[] = {{e.wov, s.wov}, {e.tp, s.tp},     {e.fn, s.fn},
                                                                      {e.fp, s.fp},   {e.f_os, s.f_os}, {e.f_us, s.f_us}};
    const char* names[] = {"wov", "tp", "fn", "fp", "f_os", "f_us"};
    for (size_t i = 0; i < 6; ++i)
        if (scores[i].first) {
            INFO(names[i]);
            CHECK(scores[i].second == Approx(*scores[i].first));
        }
}

} // namespace

TEST_CASE("perfect segmentation scores WOv 1 whatever the segment labels are")
{
    // table (gt 0) is its own segment 5; objects 1, 2 are segments 3, 4
    const Labels gt = {0, 0, 1, 1, 1, 2, 2};
    const Labels seg = {5, 5, 3, 3, 3, 4, 4};
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    CHECK(s.defined());
    CHECK(s.point_count == 7);
    CHECK(s.gt_region_count == 2);
    CHECK(s.segment_count == 3);
    checkScores(s, {1.0, 1.0, 0.0, 0.0, 0.0, 0.0});
    REQUIRE(s.regions.size() == 2);
    CHECK(s.regions[0].gt_label == 1);
    CHECK(s.regions[0].segment_label == 3);
    CHECK(s.regions[1].segment_label == 4);
}

TEST_CASE("one object split in two halves")
{
    // G_1 = 10 points, S_1 = first 5, S_2 = last 5, table in segment 3.
    // OV_1 = 5/10; WOv = 0.5; tp = 0.5, fn = 0.5, fp = 0; F_os = 1 - 5/10 = 0.5; F_us = 0
    const Labels gt = repeat({{1, 10}, {0, 2}});
    const Labels seg = repeat({{1, 5}, {2, 5}, {3, 2}});
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    checkScores(s, {0.5, 0.5, 0.5, 0.0, 0.5, 0.0});
    // equal IoU and overlap: the smaller segment label wins
    CHECK(s.regions[0].segment_label == 1);
}

TEST_CASE("WOv weights each object by its size")
{
    // G_1 = 8 points split 6 + 2, G_2 = 4 points segmented perfectly.
    // OV_1 = 6/8, OV_2 = 1; WOv = (8 * 0.75 + 4 * 1) / 12 = 10/12
    // tp = (0.75 + 1) / 2 = 0.875; fn = (0.25 + 0) / 2 = 0.125; fp = 0
    // F_os = 1 - (6 + 4) / 12 = 1/6; F_us = 0
    const Labels gt = repeat({{1, 8}, {2, 4}});
    const Labels seg = repeat({{7, 6}, {8, 2}, {9, 4}});
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    checkScores(s, {10.0 / 12.0, 0.875, 0.125, 0.0, 1.0 / 6.0, 0.0});
}

TEST_CASE("two objects merged into one segment")
{
    // G_1 = 6, G_2 = 4, one segment S of 10 points. OV_1 = 6/10, OV_2 = 4/10
    // WOv = (6 * 0.6 + 4 * 0.4) / 10 = 0.52; tp = 1, fn = 0; fp = (4/10 + 6/10) / 2 = 0.5
    // F_os = 1 - 10/10 = 0; F_us = (4 + 6) / 10 = 1
    const Labels gt = repeat({{1, 6}, {2, 4}});
    const Labels seg = repeat({{7, 10}});
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    checkScores(s, {0.52, 1.0, 0.0, 0.5, 0.0, 1.0});
    CHECK(s.regions[0].segment_label == 7);
    CHECK(s.regions[1].segment_label == 7);
}

TEST_CASE("a segment spilling onto the background counts its background points")
{
    // G_1 = 8, S = G_1 + 2 table points. OV = 8/10; fp = 2/10; F_us = 2/8; F_os = 0
    const Labels gt = repeat({{1, 8}, {0, 2}, {0, 5}});
    const Labels seg = repeat({{4, 10}, {5, 5}});
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    checkScores(s, {0.8, {}, {}, 0.2, 0.0, 0.25});
}

TEST_CASE("segment label 0 is unlabeled, not a segment")
{
    // G_1 = 4 points, two of them unlabeled. OV = 2/4; fn = 0.5; F_os = 0.5; fp = 0
    const Labels gt = {1, 1, 1, 1};
    const Labels seg = {3, 3, 0, 0};
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    CHECK(s.segment_count == 1);
    checkScores(s, {0.5, {}, 0.5, 0.0, 0.5, {}});
}

TEST_CASE("an object no segment touches scores OV 0 and |FP|/|S| = 0")
{
    // G_1 perfect (2 points), G_2 (2 points) only unlabeled. WOv = (2 * 1 + 2 * 0) / 4 = 0.5
    // tp = (1 + 0) / 2 = 0.5; fn = (0 + 1) / 2 = 0.5; fp = 0; F_os = 1 - 2/4 = 0.5
    const Labels gt = {1, 1, 2, 2};
    const Labels seg = {3, 3, 0, 0};
    const SegmentationScores s = evaluateSegmentation(gt, seg);
    checkScores(s, {0.5, 0.5, 0.5, 0.0, 0.5, {}});
    REQUIRE(s.regions.size() == 2);
    CHECK(s.regions[1].segment_label == 0);
    CHECK(s.regions[1].ov == 0.0);
}

TEST_CASE("empty inputs and ground truth without objects give defined zero scores")
{
    const SegmentationScores empty = evaluateSegmentation({}, {});
    CHECK_FALSE(empty.defined());
    CHECK(empty.point_count == 0);
    CHECK(empty.wov == 0.0);
    CHECK(empty.fp == 0.0);
    CHECK(empty.f_os == 0.0);
    CHECK(empty.regions.empty());

    const SegmentationScores background = evaluateSegmentation({0, 0, 0}, {1, 1, 2});
    CHECK_FALSE(background.defined());
    CHECK(background.segment_count == 2);
    CHECK(background.wov == 0.0);
    CHECK(background.f_us == 0.0);
}

TEST_CASE("labels of different sizes throw invalid_argument naming both sizes")
{
    CHECK_THROWS_MATCHES(
        evaluateSegmentation({1, 1, 1}, {1, 1, 1, 1, 1}), std::invalid_argument,
        Catch::Matchers::Message("evaluateSegmentation: ground truth has 3 labels but the segmentation has 5"));
}

TEST_CASE("verified object: coverage and false-positive ratio against the most overlapped object")
{
    // object 1 = indices 2..5, object 2 = 6..9, background 0..1
    const Labels gt = {0, 0, 1, 1, 1, 1, 2, 2, 2, 2};

    SECTION("perfect")
    {
        const VerificationScores v = evaluateVerifiedObject(gt, {2, 3, 4, 5});
        CHECK(v.matched_gt_label == 1);
        CHECK(v.coverage == Approx(1.0));
        CHECK(v.false_positive_ratio == Approx(0.0));
    }
    SECTION("partial, with background and a neighbour's point")
    {
        // V = {2,3,4,6,0}: 3 on object 1, 1 on object 2, 1 background. coverage 3/4, fp 2/5
        const VerificationScores v = evaluateVerifiedObject(gt, {2, 3, 4, 6, 0});
        CHECK(v.matched_gt_label == 1);
        CHECK(v.verified_points == 5);
        CHECK(v.gt_object_size == 4);
        CHECK(v.overlap == 3);
        CHECK(v.coverage == Approx(0.75));
        CHECK(v.false_positive_ratio == Approx(0.4));
    }
    SECTION("duplicates count once")
    {
        const VerificationScores v = evaluateVerifiedObject(gt, {7, 7, 8});
        CHECK(v.matched_gt_label == 2);
        CHECK(v.verified_points == 2);
        CHECK(v.coverage == Approx(0.5));
        CHECK(v.false_positive_ratio == Approx(0.0));
    }
    SECTION("a tie goes to the smaller ground-truth label")
    {
        CHECK(evaluateVerifiedObject(gt, {2, 6}).matched_gt_label == 1);
    }
    SECTION("only background: no match, all points false positives")
    {
        const VerificationScores v = evaluateVerifiedObject(gt, {0, 1});
        CHECK(v.matched_gt_label == 0);
        CHECK(v.coverage == 0.0);
        CHECK(v.false_positive_ratio == Approx(1.0));
    }
    SECTION("empty object")
    {
        const VerificationScores v = evaluateVerifiedObject(gt, {});
        CHECK(v.matched_gt_label == 0);
        CHECK(v.verified_points == 0);
        CHECK(v.coverage == 0.0);
        CHECK(v.false_positive_ratio == 0.0);
        CHECK(evaluateVerifiedObject({}, {}).verified_points == 0);
    }
    SECTION("an index outside the cloud throws out_of_range naming it and the size")
    {
        CHECK_THROWS_MATCHES(
            evaluateVerifiedObject(gt, {2, 10}), std::out_of_range,
            Catch::Matchers::Message("evaluateVerifiedObject: point index 10 is outside the cloud of 10 points"));
    }
}

TEST_CASE("ground-truth points without a position become background")
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<float> xyz = {0, 0, 1, nan, nan, nan, 0, 0, 1, 0, std::numeric_limits<float>::infinity(), 1};
    CHECK(withoutInvalidPoints({1, 1, 2, 2}, xyz) == Labels{1, 0, 2, 0});
    CHECK(withoutInvalidPoints({}, {}).empty());
    CHECK_THROWS_MATCHES(withoutInvalidPoints({1, 1}, {0, 0, 1}), std::invalid_argument,
                         Catch::Matchers::Message("withoutInvalidPoints: 2 labels need 6 coordinates, got 3"));
}
