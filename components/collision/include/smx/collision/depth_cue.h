// The depth-change cue of the collision detector: BEYOND THE PAPER. Schiebener, Vahrenkamp, Asfour detect
// the object's motion by optical flow only (III-B, III-C) and find motion along the optical axis the
// weakest case (Table II: 72 % at 90 deg): it barely changes the image. A depth camera (the simulator's
// Kinect-like head, a stereo head's disparity) sees that motion directly. This cue takes the depth images
// of the pair (registered with the colour images), aligns the later one to the earlier by the scene's
// ego-motion homography (the one the flow is compensated with), subtracts the static scene's remaining
// depth change (a plane in normalised image coordinates, fitted outside hand and region), and counts the
// pixels whose smoothed depth changed. Like the flow's clusters (III-C): a collision when most of the changed
// pixels lie in the region in front of the hand, hand and arm in neither count. Off by default
// (CollisionParams::depth.enabled, property `depth_cue`).
// Plain data: depth images are CV_32FC1 in metres along the optical axis, NaN or <= 0 where missing.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>

namespace smx::collision {

struct DepthCueParams
{
    bool enabled = false; // beyond the paper: off is the paper's method (flow only)
    // A pixel's depth changed when its residual depth change, averaged over a window x window box
    // (processing px), exceeds min_change plus registration_px times the local depth gradient (m per
    // processing px: on a surface seen obliquely a small misalignment of the pair looks like a change).
    // min_change: 5 mm along the ray is Table II's displacement; the simulator's Kinect-like depth has
    // σ 1.9 mm and 3.2 mm disparity steps at 1 m, 0.3 mm after the 2x2 and 5x5 averages.
    // registration_px 0.2: Table II at 70 deg 70 % with 0.5, 100 % with 0.2, no false alarm either way
    // (smx eval visual-collision --trials 10, README).
    float min_change = 0.002f;    // m
    float registration_px = 0.2f; // processing px
    int window = 5;               // processing px
    // Pixels at depth discontinuities (the depth range over 3x3 above this, in either image) and pixels
    // whose depth changed by more than max_change (occlusion, not motion) are not counted.
    float max_step = 0.02f;   // m
    float max_change = 0.05f; // m
    // The decision, as the flow's (III-C): a / n > ratio_threshold (CollisionParams::ratio_threshold),
    // and a at least min_region_fraction of the region's counted pixels.
    float min_region_fraction = 0.08f;
};

// What the cue saw in one pair (pixel counts at the processing scale).
struct DepthCueResult
{
    bool evaluated = false; // both depth images given and of the image's size
    bool collision = false;
    uint32_t changed = 0;               // n: changed pixels in the image, hand and arm left out
    uint32_t changed_region = 0;        // a: of them in the region
    uint32_t region_pixels = 0;         // counted (valid) pixels in the region
    float mean_change = 0;              // m: the mean residual change of the changed pixels in the region (signed)
    float static_change[3] = {0, 0, 0}; // the fitted static change: dz / z = a + b x_n + c y_n
};

// Depth (CV_32FC1, m) resized by scale: the mean of the valid pixels under each output pixel, NaN where
// fewer than half are valid. Throws std::invalid_argument for another type.
cv::Mat depthAtScale(const cv::Mat& depth, float scale);

// The residual depth change from prev to next (both at one resolution), CV_32FC1 with NaN where not
// counted: next sampled at H x (H: prev pixel -> next pixel, the scene's motion; empty: identity) minus
// prev, minus the static change fitted outside `exclude` (CV_8U, 255 = hand or region). fx, cx, cy: the
// intrinsics at this resolution (square pixels). `model` gets the fitted static change (3 coefficients).
cv::Mat depthChange(const cv::Mat& prev, const cv::Mat& next, const cv::Mat& H, const cv::Mat& exclude, float fx,
                    float cx, float cy, const DepthCueParams& p, float model[3]);

// Changed pixels (CV_8U, 255) of a residual depth change: box-averaged over p.window, above the
// gradient-aware threshold. `prev` gives the local gradient.
cv::Mat changedPixels(const cv::Mat& change, const cv::Mat& prev, const DepthCueParams& p);

// The decision on the changed pixels (III-C's rule, applied to them): counts with the hand mask left out.
void decideDepth(const cv::Mat& changed, const cv::Mat& change, const cv::Mat& handMask, const cv::Rect& region,
                 const DepthCueParams& p, float ratio_threshold, DepthCueResult& r);

} // namespace smx::collision
