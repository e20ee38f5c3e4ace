// The object signature (Mustafa et al., sections III-E to III-G): relations between all pairs of
// textlets -- angle, distance, normal distance (shape) and the averaged colour (CIELAB) -- binned into
// histograms, smoothed by a separable Gaussian. The paper's best settings (section IV-C) are the
// defaults: a 2D angle-distance histogram of 12 x 12 bins (sigma 0.5 bin) and 1D L, a, b histograms of
// 10 bins each (sigma 1 bin).
#pragma once

#include <smx/multiview/textlets.h>

#include <vector>

namespace smx::multiview {

// Section III-E, the shape relations of a pair.
float angleRelation(const Textlet& a, const Textlet& b);          // degrees, 0..180: R_a
float distanceRelation(const Textlet& a, const Textlet& b);       // m: R_d
float normalDistanceRelation(const Textlet& a, const Textlet& b); // m, inward positive: R_nd

struct HistogramParams
{
    int shape_bins = 12;       // section IV-C: angle-distance, 12 bins a dimension
    int color_bins = 10;       // L, a, b: 10 bins each
    float max_distance = 0.4f; // m: the distance axis spans 0..this (farther pairs in the last bin)
    float shape_sigma = 0.5f;  // bins: the Gaussian smoothing of the shape histogram (eq. 7)
    float color_sigma = 1.0f;  // bins: of the colour histograms
};

enum class Cue { Shape, Color, Combined };
const char* cueName(Cue cue);

// Each histogram normalized to sum 1 (the number of textlets, and so of pairs, varies with the views).
struct Signature
{
    std::vector<float> shape; // shape_bins^2: angle (rows) x distance (columns)
    std::vector<float> color; // 3 x color_bins: L (0..100), a, b (-100..100)
    int textlets = 0;

    // The feature vector f of the cue (combined: shape then colour).
    std::vector<float> features(Cue cue) const;
};

// The L1 distance of two histograms (feature vectors) of one length: how far two signatures are apart.
float l1Distance(const std::vector<float>& a, const std::vector<float>& b);

// Throws std::invalid_argument for fewer than two textlets (no pair) or bad parameters.
Signature signature(const std::vector<Textlet>& textlets, const HistogramParams& params = {});

// Eq. 7 by the kernel's separability: a 1D Gaussian along each dimension in turn (dims[0] slowest), its
// radius ceil(3 sigma) (the three-sigma rule), weights renormalized where it leaves the histogram.
void smoothHistogram(std::vector<float>& histogram, const std::vector<int>& dims, float sigma);

} // namespace smx::multiview
