// Segmentation quality measures on plain label vectors (no DDS, no images).
//   - LCCP paper (Stein et al., CVPR 2014), appendix B: WOv (eq. 6), tp/fp/fn (eq. 7), F_os/F_us (eq. 8).
//   - Push verification paper (Schiebener, Ude, Asfour, ICRA 2014), sec. V-C and Fig. 6:
//     coverage and false-positive ratio of the verified object.
//
// Label conventions (see components/evaluator/README.md, "Choices"):
//   - ground truth: 0 = background (table, floor, unlabeled); every other label is one object G_i.
//     Background points never form a ground-truth region, so they never enter sum_i |G_i|.
//   - segmentation: 0 = unlabeled (e.g. NaN points); such points belong to no segment S_j.
//     A segment's size |S_j| counts all its points, also those on ground-truth background, so a
//     segment spilling onto the table lowers OV_i and raises fp / F_us.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace smx::evaluator {

using Label = uint32_t;
using Labels = std::vector<Label>;

// One ground-truth region G_i and its best-overlapping segment S_i (argmax of |G ∩ S| / |G ∪ S|).
struct RegionScore
{
    Label gt_label = 0;
    size_t gt_size = 0;      // |G_i|
    Label segment_label = 0; // S_i; 0 when no segment overlaps G_i
    size_t segment_size = 0; // |S_i|
    size_t overlap = 0;      // |TP_i| = |G_i ∩ S_i|
    double ov = 0;           // OV_i
};

struct SegmentationScores
{
    size_t point_count = 0;
    size_t gt_region_count = 0; // N_G
    size_t segment_count = 0;   // distinct non-zero segment labels
    double wov = 0;
    double tp = 0;
    double fp = 0;
    double fn = 0;
    double f_os = 0;
    double f_us = 0;
    std::vector<RegionScore> regions; // sorted by gt_label
    // False when the ground truth has no object (N_G = 0): then every score is 0 by definition.
    bool defined() const { return gt_region_count > 0; }
};

// Compares a segmentation with the ground truth, point by point.
// Throws std::invalid_argument naming both sizes when they differ.
SegmentationScores evaluateSegmentation(const Labels& groundTruth, const Labels& segments);

// The ground truth with every point whose position is not finite (a missing depth pixel) set to 0,
// since no segmenter can label a point without a position. xyz holds 3 floats per point;
// throws std::invalid_argument naming both sizes when xyz.size() != 3 * labels.size().
Labels withoutInvalidPoints(const Labels& groundTruth, const std::vector<float>& xyz);

struct VerificationScores
{
    size_t verified_points = 0;      // |V|, distinct indices
    Label matched_gt_label = 0;      // the ground-truth object V overlaps most; 0 when none
    size_t gt_object_size = 0;       // |G*|
    size_t overlap = 0;              // |V ∩ G*|
    double coverage = 0;             // |V ∩ G*| / |G*|
    double false_positive_ratio = 0; // |V \ G*| / |V|
};

// Scores a verified object given as indices into the ground-truth cloud.
// Duplicate indices count once. Throws std::out_of_range naming the index and the cloud size.
VerificationScores evaluateVerifiedObject(const Labels& groundTruth, const std::vector<uint32_t>& pointIndices);

} // namespace smx::evaluator
