// Detection of change between the clouds before and after a push (Schiebener et al., section III-C).
#pragma once

#include <smx/push_verifier/rgbd_cloud.h>

namespace smx::push_verifier {

struct ChangeParams
{
    int maxShiftPx = 4;              // section III-C: "shift the new image by up to four pixels"
    float depthThreshold = 0.015f;   // m; a depth step counts as change above max(this, 3 sigma(z))
    float colorThreshold = 0.08f;    // normalized-RGB distance counting as a colour change
    float minBrightness = 30.0f;     // r+g+b below this: colour too dark to compare, depth only
    float neighbourRadius = 0.01f;   // m; unorganized clouds: no point within this radius = change
    // Section III-C speaks of changed image *regions*: unchanged pixels enclosed by changed ones (the
    // inside of a unicoloured face that moved less than its own extent, so that it still covers itself)
    // belong to the region. Organized clouds: enclosed unchanged areas up to this many pixels are
    // filled; 0 turns it off.
    size_t maxHolePixels = 20000;
};

struct ChangeResult
{
    std::vector<uint8_t> changedBefore;  // per point of the cloud before the push
    std::vector<uint8_t> changedAfter;   // per point of the cloud after the push
    // Changed points of the cloud after the push where something appeared (nearer than before, or a
    // new colour at the same depth), not where an object left and uncovered what lay behind it.
    // Filled holes (see ChangeParams::maxHolePixels) count as appeared: they lie inside a moved object.
    // Organized clouds only; empty otherwise.
    std::vector<uint8_t> appearedAfter;
    int shiftX = 0;                      // organized: best shift of the new image, pixels
    int shiftY = 0;
    size_t changedPointsBefore = 0;
    size_t changedPointsAfter = 0;
    bool anything() const { return changedPointsBefore + changedPointsAfter > 0; }
};

// Organized clouds of equal size: per pixel, with the shift of up to maxShiftPx that gives the
// least difference; otherwise nearest neighbour distance and colour change. Throws
// std::invalid_argument for malformed clouds (sizes) or organized clouds of different sizes.
ChangeResult detectChange(const RgbdCloud& before, const RgbdCloud& after, const ChangeParams& params = {});

// Kinect depth noise, sigma(z) = 0.0012 + 0.0019 (z - 0.4)^2 m (Nguyen, Izadi, Lovell 2012, eq. 5).
inline float kinectSigma(float z) { return 0.0012f + 0.0019f * (z - 0.4f) * (z - 0.4f); }

// Fraction of a hypothesis's points that lie in changed regions (section III-C: kept when > 0.5).
double changedFraction(const Hypothesis& h, const std::vector<uint8_t>& changed);

}  // namespace smx::push_verifier
