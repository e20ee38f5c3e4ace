#include <smx/multiview/color.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::multiview {

const CheckerPatches& checkerReference()
{
    // X-Rite ColorChecker Classic, sRGB (D65), as X-Rite publishes them for the post-2009 formulation.
    static const CheckerPatches patches = {{
        {115, 82, 68},   {194, 150, 130}, {98, 122, 157},  {87, 108, 67},   {133, 128, 177}, {103, 189, 170},
        {214, 126, 44},  {80, 91, 166},   {193, 90, 99},   {94, 60, 108},   {157, 188, 64},  {224, 163, 46},
        {56, 61, 150},   {70, 148, 73},   {175, 54, 60},   {231, 199, 31},  {187, 86, 149},  {8, 133, 161},
        {243, 243, 242}, {200, 200, 200}, {160, 160, 160}, {122, 122, 121}, {85, 85, 85},    {52, 52, 52},
    }};
    return patches;
}

Rgb ColorCalibration::apply(const Rgb& rgb) const
{
    const Rgb normalized = scale * rgb + Rgb::Constant(offset); // eq. 1
    return (transform * normalized).cwiseMax(0.0f).cwiseMin(255.0f); // eq. 2
}

ColorCalibration calibrate(const CheckerPatches& measured, const CheckerPatches& reference, const CalibrationParams& p)
{
    if (!(p.margin >= 0 && p.margin < 64))
        throw std::invalid_argument("colour calibration margin " + std::to_string(p.margin) + " is outside 0..64");
    const float white = measured[kCheckerWhite].mean(), black = measured[kCheckerBlack].mean();
    if (!(white - black >= p.min_contrast))
        throw std::invalid_argument("colour checker not found: its white patch (grey " + std::to_string(white) +
                                    ") is not brighter than its black patch (grey " + std::to_string(black) + ") by " +
                                    std::to_string(p.min_contrast));
    const float ref_white = reference[kCheckerWhite].mean(), ref_black = reference[kCheckerBlack].mean();
    if (!(ref_white - ref_black >= p.min_contrast))
        throw std::invalid_argument("colour calibration: the reference white and black patches are not apart");
    ColorCalibration c;
    // Eq. 1: s = (256 - 2m) / (w_o - b_o); the translation puts b_o at m (the paper writes t = m - b_o,
    // which does so before scaling): I_n = s I + (m - s b_o).
    c.scale = (256 - 2 * p.margin) / (white - black);
    c.offset = p.margin - c.scale * black;
    // The reference normalized alike, so that M is linear between two images of the same range (with the
    // raw reference, a linear M would have to lift the normalized black m to the checker's black).
    const float ref_scale = (256 - 2 * p.margin) / (ref_white - ref_black), ref_offset = p.margin - ref_scale * ref_black;
    // Eq. 2: M, the least-squares solution of M N = R over the 24 patches (N normalized, R reference).
    Eigen::Matrix<float, 3, 24> n, r;
    for (int k = 0; k < 24; ++k) {
        n.col(k) = c.scale * measured[static_cast<size_t>(k)] + Rgb::Constant(c.offset);
        r.col(k) = ref_scale * reference[static_cast<size_t>(k)] + Rgb::Constant(ref_offset);
    }
    const Eigen::Matrix3f nnt = n * n.transpose();
    c.transform = (r * n.transpose()) * nnt.inverse();
    c.residual = std::sqrt((c.transform * n - r).squaredNorm() / 24);
    return c;
}

Eigen::Vector3f srgbToLab(const Rgb& rgb)
{
    // sRGB companding undone, then XYZ (D65) and CIELAB (Lindbloom's formulae; the paper's footnote 7).
    const auto linear = [](float v) {
        const float c = std::clamp(v / 255.0f, 0.0f, 1.0f);
        return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
    };
    const Eigen::Vector3f l(linear(rgb.x()), linear(rgb.y()), linear(rgb.z()));
    Eigen::Matrix3f m;
    m << 0.4124564f, 0.3575761f, 0.1804375f, 0.2126729f, 0.7151522f, 0.0721750f, 0.0193339f, 0.1191920f, 0.9503041f;
    const Eigen::Vector3f xyz = m * l;
    const Eigen::Vector3f white(0.95047f, 1.0f, 1.08883f);
    const auto f = [](float t) {
        constexpr float e = 216.0f / 24389.0f, k = 24389.0f / 27.0f;
        return t > e ? std::cbrt(t) : (k * t + 16) / 116;
    };
    const float fx = f(xyz.x() / white.x()), fy = f(xyz.y() / white.y()), fz = f(xyz.z() / white.z());
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

} // namespace smx::multiview
