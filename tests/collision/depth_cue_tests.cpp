// The depth-change cue (beyond the paper): its steps on plain depth images, and the detector with it on the
// synthetic pairs of smx_datasets_collision (motion along the optical axis that the flow does not see).
#include <smx/collision/collision_detector.h>
#include <smx/collision/depth_cue.h>
#include <smx/datasets/collision_scene.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

using namespace smx::collision;
using namespace smx::datasets;

namespace {

// The hand 60 cm in front of the camera, 5 mm along +x between the frames; the background at 0.9 m.
SyntheticSpec depthScene()
{
    return syntheticHandScene();
}

// An 80x80 object on the region in front of hand1, moving with the ego-motion in the image (no flow of its
// own) and `dz` along the optical axis.
SyntheticPatch axialObject(const SyntheticSpec& s, float dz)
{
    const Region r = regionInFront(s.hand1, Eigen::Vector3f::UnitX(), s.intrinsics, s.size, CollisionParams{});
    const cv::Rect rect(cvRound(r.centre_px.x) - 40, cvRound(r.centre_px.y) - 40, 80, 80);
    SyntheticPatch p{rect, {s.ego(0, 2), s.ego(1, 2)}, 11};
    p.depth = 0.62f;
    p.depth_change = dz;
    return p;
}

CollisionResult runWithDepth(const SyntheticSpec& s, bool depthCue)
{
    CollisionParams p;
    p.depth.enabled = depthCue;
    CollisionDetector d(p);
    const SyntheticPair pair = makeSyntheticPair(s);
    REQUIRE(d.detect(pair.first, pair.depth_first, s.hand0).warning == "first image");
    return d.detect(pair.second, pair.depth_second, s.hand1);
}

std::string describe(const DepthCueResult& r)
{
    return "n=" + std::to_string(r.changed) + " a=" + std::to_string(r.changed_region) +
           " region=" + std::to_string(r.region_pixels) + " mean change " + std::to_string(r.mean_change);
}

} // namespace

TEST_CASE("depth cue: 5 mm along the optical axis in front of the hand is a collision the flow misses")
{
    for (float dz : {0.005f, -0.005f, 0.01f}) {
        SyntheticSpec s = depthScene();
        s.patches.push_back(axialObject(s, dz));
        const CollisionResult flowOnly = runWithDepth(s, false);
        const CollisionResult both = runWithDepth(s, true);
        INFO("dz " << dz << ": " << describe(both.depth));
        CHECK_FALSE(flowOnly.collision); // the image does not change: nothing for the flow
        CHECK_FALSE(flowOnly.depth.evaluated);
        REQUIRE(both.depth.evaluated);
        CHECK_FALSE(both.flow_collision);
        CHECK(both.depth.collision);
        CHECK(both.collision);
        CHECK(std::abs(both.depth.mean_change - dz) < 0.002f);
        CHECK(double(both.depth.changed_region) / double(both.depth.changed) > 0.5);
        CHECK(both.fingertip >= 0);
    }
}

TEST_CASE("depth cue: ego-motion, noise and the moving hand alone are no collision")
{
    for (const cv::Matx23f ego :
         {cv::Matx23f(1, 0, 3, 0, 1, -2), cv::Matx23f(1, 0, -2, 0, 1, 1), cv::Matx23f(1, 0, 0, 0, 1, 0)}) {
        SyntheticSpec s = depthScene();
        s.ego = ego;
        s.patches.push_back(axialObject(s, 0.0f)); // the object still, 5 cm in front of the background
        const CollisionResult r = runWithDepth(s, true);
        INFO("ego " << ego(0, 2) << ", " << ego(1, 2) << ": " << describe(r.depth));
        REQUIRE(r.depth.evaluated);
        CHECK_FALSE(r.depth.collision);
        CHECK_FALSE(r.collision);
        CHECK(r.depth.changed_region < r.depth.region_pixels / 20);
    }
}

TEST_CASE("depth cue: a distractor moving along the optical axis far from the hand is no collision")
{
    SyntheticSpec s = depthScene();
    SyntheticPatch far{cv::Rect(40, 360, 90, 90), {s.ego(0, 2), s.ego(1, 2)}, 21};
    far.depth_change = 0.01f;
    s.patches.push_back(far);
    const CollisionResult r = runWithDepth(s, true);
    INFO(describe(r.depth));
    REQUIRE(r.depth.evaluated);
    CHECK(r.depth.changed > 1000);  // it is seen ...
    CHECK_FALSE(r.depth.collision); // ... outside the region
}

TEST_CASE("depth cue: the static scene's depth change is fitted and subtracted")
{
    // A plane at 1 m whose depth changes by z (0.001 + 0.004 x_n - 0.002 y_n), as a small camera rotation
    // changes it; an object patch moving 5 mm more in the middle.
    const int W = 160, H = 120;
    const float fx = 130, cx = 79.5f, cy = 59.5f;
    cv::Mat prev(H, W, CV_32FC1), next(H, W, CV_32FC1);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float z = 1.0f + 0.001f * float(y), xn = (x - cx) / fx, yn = (y - cy) / fx;
            prev.at<float>(y, x) = z;
            next.at<float>(y, x) = z + z * (0.001f + 0.004f * xn - 0.002f * yn);
        }
    const cv::Rect object(70, 50, 20, 20);
    next(object) += 0.005f;
    cv::Mat exclude(H, W, CV_8U, cv::Scalar(0));
    exclude(cv::Rect(60, 40, 40, 40)).setTo(255); // the region
    DepthCueParams p;
    float model[3];
    const cv::Mat change = depthChange(prev, next, cv::Mat(), exclude, fx, cx, cy, p, model);
    CHECK(model[0] == Approx(0.001f).margin(1e-4));
    CHECK(model[1] == Approx(0.004f).margin(2e-4));
    CHECK(model[2] == Approx(-0.002f).margin(2e-4));
    CHECK(change.at<float>(10, 10) == Approx(0.0f).margin(1e-4));
    CHECK(change.at<float>(60, 80) == Approx(0.005f).margin(3e-4));
    const cv::Mat changed = changedPixels(change, prev, p);
    CHECK(cv::countNonZero(changed(object)) > object.area() / 2);
    CHECK(cv::countNonZero(changed) - cv::countNonZero(changed(object)) < 120); // the box's spread only
    DepthCueResult r;
    decideDepth(changed, change, cv::Mat(), cv::Rect(60, 40, 40, 40), p, 0.5f, r);
    CHECK(r.collision);
    CHECK(r.changed_region == r.changed);
    // The hand mask over the object: in neither count.
    cv::Mat hand(H, W, CV_8U, cv::Scalar(0));
    hand(cv::Rect(64, 44, 32, 32)).setTo(255);
    decideDepth(changed, change, hand, cv::Rect(60, 40, 40, 40), p, 0.5f, r);
    CHECK_FALSE(r.collision);
}

TEST_CASE("depth cue: depth discontinuities and occlusions are not counted")
{
    cv::Mat prev(60, 60, CV_32FC1, cv::Scalar(1.0f)), next = prev.clone();
    prev(cv::Rect(0, 0, 30, 60)).setTo(0.8f); // a 20 cm step at x = 30
    next(cv::Rect(0, 0, 31, 60)).setTo(0.8f); // ... moved by one pixel
    DepthCueParams p;
    float model[3];
    const cv::Mat change = depthChange(prev, next, cv::Mat(), cv::Mat(), 60, 29.5f, 29.5f, p, model);
    for (int x = 29; x <= 31; ++x)
        CHECK(std::isnan(change.at<float>(30, x)));
    CHECK(change.at<float>(30, 10) == Approx(0.0f).margin(1e-5));
    CHECK(cv::countNonZero(changedPixels(change, prev, p)) == 0);
}

TEST_CASE("depth cue: depth at the processing scale averages the valid pixels")
{
    const float nan = std::numeric_limits<float>::quiet_NaN();
    cv::Mat d = (cv::Mat_<float>(2, 4) << 1.0f, 1.2f, 2.0f, nan, 1.4f, 1.4f, nan, nan);
    const cv::Mat half = depthAtScale(d, 0.5f);
    REQUIRE(half.size() == cv::Size(2, 1));
    CHECK(half.at<float>(0, 0) == Approx(1.25f));
    CHECK(std::isnan(half.at<float>(0, 1))); // 1 of 4 valid
    d.at<float>(1, 2) = 0.0f;                // 0: missing as NaN
    CHECK(std::isnan(depthAtScale(d, 0.5f).at<float>(0, 1)));
}

TEST_CASE("depth cue: bad depth input is an error naming it")
{
    const cv::Mat mm(10, 10, CV_16UC1, cv::Scalar(900));
    CHECK_THROWS_WITH(depthAtScale(mm, 0.5f), Catch::Contains("CV_32FC1"));
    CHECK_THROWS_WITH(depthAtScale(cv::Mat(), 0.5f), Catch::Contains("empty"));
    const cv::Mat a(10, 10, CV_32FC1, cv::Scalar(1.0f)), b(12, 10, CV_32FC1, cv::Scalar(1.0f));
    float model[3];
    CHECK_THROWS_WITH(depthChange(a, b, cv::Mat(), cv::Mat(), 10, 5, 5, DepthCueParams{}, model),
                      Catch::Contains("differ in size"));
    CollisionParams p;
    p.depth.enabled = true;
    CollisionDetector det(p);
    const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
    CHECK_THROWS_WITH(det.detect(image, cv::Mat(240, 320, CV_32FC1, cv::Scalar(1.0f)), syntheticHand({0, 0, 0.6f})),
                      Catch::Contains("320x240") && Catch::Contains("640x480"));
}
