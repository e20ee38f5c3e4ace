// Section III-C: the calibration undoes a camera's colour distortion from the checker alone; CIELAB.
#include <smx/multiview/color.h>

#include <catch2/catch.hpp>

#include <random>

using namespace smx::multiview;

namespace {

// A camera that mixes the channels (a colour cast) and scales them (the light), with a little noise.
Rgb seenBy(const Eigen::Matrix3f& camera, const Rgb& c)
{
    return (camera * c).cwiseMin(255.0f);
}

CheckerPatches checkerSeenBy(const Eigen::Matrix3f& camera, std::mt19937& rng)
{
    std::normal_distribution<float> noise(0, 1.0f);
    CheckerPatches seen;
    for (size_t k = 0; k < 24; ++k)
        seen[k] = seenBy(camera, checkerReference()[k]) + Rgb(noise(rng), noise(rng), noise(rng));
    return seen;
}

} // namespace

TEST_CASE("colour: two cameras with different casts and light agree after the calibration")
{
    Eigen::Matrix3f dark, warm;
    dark << 0.55f, 0.08f, 0.02f, 0.05f, 0.6f, 0.04f, 0.02f, 0.06f, 0.45f; // dim and bluish-poor
    warm << 1.05f, 0.05f, 0.0f, 0.02f, 0.85f, 0.03f, 0.0f, 0.02f, 0.6f;   // bright and yellowish
    std::mt19937 rng(1);
    const ColorCalibration a = calibrate(checkerSeenBy(dark, rng)), b = calibrate(checkerSeenBy(warm, rng));
    const CheckerPatches seen = checkerSeenBy(dark, rng);
    // Eq. 1: the seen white and black go to the margins' grey.
    CHECK((a.scale * seen[kCheckerWhite] + Rgb::Constant(a.offset)).mean() == Approx(246).margin(2));
    CHECK((a.scale * seen[kCheckerBlack] + Rgb::Constant(a.offset)).mean() == Approx(10).margin(2));
    INFO("residuals " << a.residual << ", " << b.residual);
    CHECK(a.residual < 15); // a linear M after eq. 1's offset cannot be exact for a colour cast
    CHECK(b.residual < 15);
    // Surfaces that are not on the checker: far apart as seen, close once calibrated.
    for (const Rgb& surface : {Rgb(200, 40, 40), Rgb(30, 160, 90), Rgb(90, 90, 220), Rgb(128, 128, 128)}) {
        const Rgb sa = seenBy(dark, surface), sb = seenBy(warm, surface);
        INFO("surface " << surface.transpose() << ": seen " << sa.transpose() << " / " << sb.transpose() << ", calibrated "
                        << a.apply(sa).transpose() << " / " << b.apply(sb).transpose());
        const float before = (sa - sb).cwiseAbs().maxCoeff(), after = (a.apply(sa) - b.apply(sb)).cwiseAbs().maxCoeff();
        CHECK(before > 25);
        CHECK(after < 12);
        CHECK(after < 0.35f * before);
    }
}

TEST_CASE("colour: no checker in view is reported, not calibrated")
{
    CheckerPatches grey;
    grey.fill(Rgb(90, 90, 90));
    CHECK_THROWS_WITH(calibrate(grey), Catch::Contains("colour checker not found") && Catch::Contains("white patch"));
    CalibrationParams bad;
    bad.margin = -1;
    CHECK_THROWS_WITH(calibrate(checkerReference(), checkerReference(), bad), Catch::Contains("margin"));
}

TEST_CASE("colour: sRGB to CIELAB at known colours")
{
    const Eigen::Vector3f white = srgbToLab({255, 255, 255}), black = srgbToLab({0, 0, 0}), red = srgbToLab({255, 0, 0});
    CHECK(white.x() == Approx(100).margin(0.05));
    CHECK(std::abs(white.y()) < 0.05f);
    CHECK(std::abs(white.z()) < 0.05f);
    CHECK(black.norm() < 0.01f);
    CHECK(red.x() == Approx(53.24).margin(0.05)); // Lindbloom's calculator: (53.24, 80.09, 67.20)
    CHECK(red.y() == Approx(80.09).margin(0.1));
    CHECK(red.z() == Approx(67.20).margin(0.1));
}
