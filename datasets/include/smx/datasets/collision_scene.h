// Synthetic image pairs for the collision detector's tests and benchmark (a data set beside the simulator,
// not in smx_collision): a textured background moved by
// an ego-motion (a 2x3 affine warp between the two frames), textured patches (the object in front of the
// hand, distractors) moved by their own image motions, and the hand drawn as a textured palm disc and
// fingertip discs moved with its pose. With each pair its depth images (for the depth cue, beyond the paper):
// the background a tilted plane moved by the ego-motion, each patch at its own depth (changed by its
// depth_change in the second frame), the hand's discs at their depths, Gaussian noise.
#pragma once

#include <smx/collision/collision_detector.h>

#include <opencv2/core.hpp>

#include <cstdint>
#include <vector>

namespace smx::datasets {

struct SyntheticPatch
{
    cv::Rect rect;      // in the first frame, px
    cv::Point2f motion; // its image motion to the second frame, px (absolute, ego-motion included)
    uint32_t seed = 7;  // its texture
    float depth = 0;    // m in the first frame; 0: 5 cm in front of the background at its centre
    float depth_change = 0; // m, second frame minus first (motion along the optical axis)
};

struct SyntheticSpec
{
    cv::Size size{640, 480};
    cv::Matx23f ego = cv::Matx23f(1, 0, 3, 0, 1, -2); // background: frame-1 pixel = ego * frame-0 pixel
    std::vector<SyntheticPatch> patches;
    bool draw_hand = true;
    collision::HandState hand0, hand1; // the hand at each frame (camera frame)
    collision::Intrinsics intrinsics;
    float palm_radius = 0.04f;       // m, drawn size
    float fingertip_radius = 0.012f; // m
    uint32_t seed = 1;
    // Depth: the background plane at background_depth (image centre), rising by depth_slope per row
    // (a table seen obliquely), noise of depth_noise (σ, m) per pixel and frame.
    float background_depth = 0.9f; // m
    float depth_slope = 0.0008f;   // m per row
    float depth_noise = 0.0015f;   // m
};

struct SyntheticPair
{
    cv::Mat first, second;             // CV_8UC3 (BGR)
    cv::Mat depth_first, depth_second; // CV_32FC1, m
};

// A smooth random texture (coarse and fine noise), CV_8UC1 or CV_8UC3.
cv::Mat syntheticTexture(cv::Size size, uint32_t seed, int channels = 3);

SyntheticPair makeSyntheticPair(const SyntheticSpec& spec);

// A hand at palm (camera frame) approaching along +x of the image with two fingertips 8 cm ahead
// of the palm, 4 cm above and below it.
collision::HandState syntheticHand(const Eigen::Vector3f& palm, const Eigen::Vector3f& approach = Eigen::Vector3f::UnitX());

// The tests' and the benchmark's scene: the hand 60 cm in front of the camera, moving 5 mm along +x
// (4.4 px in the image) between the frames; no patches.
SyntheticSpec syntheticHandScene();

} // namespace smx::datasets
