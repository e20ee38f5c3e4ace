#include <smx/evaluator/measures.h>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace smx::evaluator {

namespace {

double ratio(double num, double den)
{
    return den > 0 ? num / den : 0.0;
}

// Best estimator of one region: largest IoU; ties go to the larger overlap, then the smaller label.
RegionScore bestSegment(Label g, size_t gSize, const std::map<Label, size_t>& overlaps,
                        const std::map<Label, size_t>& segmentSizes)
{
    RegionScore r;
    r.gt_label = g;
    r.gt_size = gSize;
    for (const auto& [s, n] : overlaps) {
        const size_t sSize = segmentSizes.at(s);
        // Appendix B.1: OV_i = max_j |G_i ∩ S_j| / |G_i ∪ S_j|
        const double iou = ratio(double(n), double(gSize + sSize - n));
        if (iou > r.ov || (iou == r.ov && n > r.overlap)) {
            r.ov = iou;
            r.segment_label = s;
            r.segment_size = sSize;
            r.overlap = n;
        }
    }
    return r;
}

} // namespace

SegmentationScores evaluateSegmentation(const Labels& groundTruth, const Labels& segments)
{
    if (groundTruth.size() != segments.size()) {
        throw std::invalid_argument("evaluateSegmentation: ground truth has " + std::to_string(groundTruth.size()) +
                                    " labels but the segmentation has " + std::to_string(segments.size()));
    }
    std::map<Label, size_t> gtSizes, segmentSizes;
    std::map<Label, std::map<Label, size_t>> overlaps; // gt label -> segment label -> |G ∩ S|
    for (size_t k = 0; k < groundTruth.size(); ++k) {
        const Label g = groundTruth[k], s = segments[k];
        if (g != 0) ++gtSizes[g];
        if (s != 0) ++segmentSizes[s];
        if (g != 0 && s != 0) ++overlaps[g][s];
    }

    SegmentationScores out;
    out.point_count = groundTruth.size();
    out.gt_region_count = gtSizes.size();
    out.segment_count = segmentSizes.size();
    if (gtSizes.empty()) return out;

    static const std::map<Label, size_t> none;
    size_t allObjectPoints = 0, trueAssigned = 0, falseAssigned = 0;
    double weightedOv = 0, tpSum = 0, fpSum = 0, fnSum = 0;
    for (const auto& [g, gSize] : gtSizes) {
        const auto it = overlaps.find(g);
        RegionScore r = bestSegment(g, gSize, it == overlaps.end() ? none : it->second, segmentSizes);
        const size_t fpPoints = r.segment_size - r.overlap; // |FP_i| = |S_i \ TP_i|
        const size_t fnPoints = gSize - r.overlap;          // |FN_i| = |G_i \ TP_i|
        weightedOv += double(gSize) * r.ov;
        tpSum += ratio(double(r.overlap), double(gSize));
        fpSum += ratio(double(fpPoints), double(r.segment_size)); // 0 when no segment (S_i = ∅)
        fnSum += ratio(double(fnPoints), double(gSize));
        allObjectPoints += gSize;
        trueAssigned += r.overlap;
        falseAssigned += fpPoints;
        out.regions.push_back(r);
    }
    const double nG = double(gtSizes.size());
    // Appendix B.1, eq. 6: WOv = (1 / sum_i |G_i|) sum_i |G_i| OV_i
    out.wov = ratio(weightedOv, double(allObjectPoints));
    // Appendix B.2, eq. 7: tp = 1/N_G sum |TP_i|/|G_i|, fp = 1/N_G sum |FP_i|/|S_i|, fn = 1/N_G sum |FN_i|/|G_i|
    out.tp = tpSum / nG;
    out.fp = fpSum / nG;
    out.fn = fnSum / nG;
    // Appendix B.3, eq. 8: F_os = 1 - N_true / N_all, F_us = N_false / N_all
    out.f_os = 1.0 - ratio(double(trueAssigned), double(allObjectPoints));
    out.f_us = ratio(double(falseAssigned), double(allObjectPoints));
    return out;
}

Labels withoutInvalidPoints(const Labels& groundTruth, const std::vector<float>& xyz)
{
    if (xyz.size() != 3 * groundTruth.size()) {
        throw std::invalid_argument("withoutInvalidPoints: " + std::to_string(groundTruth.size()) + " labels need " +
                                    std::to_string(3 * groundTruth.size()) + " coordinates, got " +
                                    std::to_string(xyz.size()));
    }
    Labels out = groundTruth;
    for (size_t k = 0; k < out.size(); ++k) {
        if (!std::isfinite(xyz[3 * k]) || !std::isfinite(xyz[3 * k + 1]) || !std::isfinite(xyz[3 * k + 2])) out[k] = 0;
    }
    return out;
}

VerificationScores evaluateVerifiedObject(const Labels& groundTruth, const std::vector<uint32_t>& pointIndices)
{
    std::vector<bool> seen(groundTruth.size(), false);
    std::map<Label, size_t> hits; // gt label -> |V ∩ G| (0 = background)
    VerificationScores out;
    for (const uint32_t i : pointIndices) {
        if (i >= groundTruth.size()) {
            throw std::out_of_range("evaluateVerifiedObject: point index " + std::to_string(i) +
                                    " is outside the cloud of " + std::to_string(groundTruth.size()) + " points");
        }
        if (seen[i]) continue;
        seen[i] = true;
        ++out.verified_points;
        ++hits[groundTruth[i]];
    }
    for (const auto& [g, n] : hits) { // ascending labels: ties go to the smaller label
        if (g != 0 && n > out.overlap) {
            out.matched_gt_label = g;
            out.overlap = n;
        }
    }
    if (out.matched_gt_label != 0) {
        for (const Label g : groundTruth)
            out.gt_object_size += (g == out.matched_gt_label);
    }
    // Sec. V-C, Fig. 6 (red): segmentation ratio = fraction of the object included in the segmentation
    out.coverage = ratio(double(out.overlap), double(out.gt_object_size));
    // Sec. V-C, Fig. 6 (green): false positive rate = fraction of the segmentation not belonging to the object
    out.false_positive_ratio = ratio(double(out.verified_points - out.overlap), double(out.verified_points));
    return out;
}

} // namespace smx::evaluator
