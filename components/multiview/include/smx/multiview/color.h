// Colour for the multi-view recognition (Mustafa et al., section III-C and III-E): the colorimetric
// camera calibration against a 24-patch colour checker -- normalization into [m, 255 - m] (eq. 1) and
// the 3x3 least-squares colour transform (eq. 2) -- and sRGB to CIELAB (D65, the sensors' sRGB white).
// Colours are RGB in 0..255 as floats.
#pragma once

#include <Eigen/Core>

#include <array>

namespace smx::multiview {

using Rgb = Eigen::Vector3f;
using CheckerPatches = std::array<Rgb, 24>;

// The 24 patches of the classic colour checker (X-Rite ColorChecker Classic, row by row from "dark
// skin" to "black"), as 8-bit sRGB: X-Rite's published values. Patch 18 (index) is white, 23 black.
const CheckerPatches& checkerReference();
constexpr int kCheckerWhite = 18;
constexpr int kCheckerBlack = 23;

struct ColorCalibration
{
    float scale = 1;                                  // eq. 1: s
    float offset = 0;                                 // eq. 1: I_n = s (I - b_o) + m
    Eigen::Matrix3f transform = Eigen::Matrix3f::Identity(); // eq. 2: M
    float residual = 0; // RMS of M I_n - reference (normalized alike) over the 24 patches, 0..255 units

    // I_c = M (s I + t), clamped to 0..255: the colour as the reference checker, normalized by eq. 1,
    // would show it -- the same for every calibrated camera.
    Rgb apply(const Rgb& rgb) const;
};

struct CalibrationParams
{
    float margin = 10; // section III-C: "m, which is set to 10"
    // The checker's white and black must differ by at least this in grey (else no checker is seen).
    float min_contrast = 20;
};

// The calibration from the patches as measured in one camera's image. Throws std::invalid_argument when
// the white and black patches are not told apart (naming their grey values): no checker in view.
ColorCalibration calibrate(const CheckerPatches& measured, const CheckerPatches& reference = checkerReference(),
                           const CalibrationParams& params = {});

// sRGB (0..255) to CIELAB: L in 0..100, a and b about -128..127 (D65 white, the sRGB standard).
Eigen::Vector3f srgbToLab(const Rgb& rgb);

} // namespace smx::multiview
