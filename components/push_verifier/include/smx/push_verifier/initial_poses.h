// Initial poses for relocalizing a hypothesis after a push (Schiebener et al., section IV-A): "we
// detect image regions that resemble the hypothesis in terms of color histogram similarity and
// initialize the alignment there".
#pragma once

#include <smx/push_verifier/change_detection.h>
#include <smx/push_verifier/rgbd_cloud.h>

#include <Eigen/Geometry>

#include <vector>

namespace smx::push_verifier {

struct HistogramGuessParams
{
    int bins = 8;               // per normalized-RGB axis (r and g; b = 1 - r - g), bins x bins in all
    float minBrightness = 30;   // r+g+b below this: no colour, not counted
    float minSimilarity = 0.5f; // histogram intersection of a region with the hypothesis, 0..1
    size_t maxGuesses = 3;      // the most similar regions, at least one region size apart
    float minRegion = 0.02f;    // m; the region size follows the hypothesis's extent, within these
    float maxRegion = 0.15f;    // m
};

// Translations that move the hypothesis's centroid onto the centroid of the points of similar colour
// in a region of the cloud after the push whose colour histogram resembles the hypothesis's. Only
// changed points of `after` are searched (where the object can be now); all of them when the change
// result is empty. Best first; empty when no region is similar enough.
std::vector<Eigen::Isometry3f> colourHistogramGuesses(const RgbdCloud& before, const Hypothesis& h,
                                                      const RgbdCloud& after, const ChangeResult& change,
                                                      const HistogramGuessParams& p = {});

} // namespace smx::push_verifier
