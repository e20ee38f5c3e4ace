// Hand tracking with a particle filter (Schiebener, Vahrenkamp, Asfour, "Visual Collision Detection for
// Corrective Movements during Grasping on a Humanoid Robot", section III-A, in the deliverable's section 2.3):
// the palm pose and a reduced finger configuration, particles initialised from the red wrist marker
// (position), forward kinematics (orientation) and the measured finger angles; per image: resample by
// rating, apply the hand's relative motion from forward kinematics, add Gaussian noise, keep every particle
// within an interval around forward kinematics, rate with five cues, two iterations of simulated annealing;
// the result is the probability-weighted mean of the particles.
//
// One head camera (mono), not the paper's stereo pair: every cue is evaluated in that one image; the
// marker's distance comes from its apparent radius (see README.md).
//
// The hand model is the perception layer's (smx::perception::HandGeometry, the simulator's hand's geometry)
// with 2 finger DoF: thumb flexion and finger flexion (all three fingers together), each rotating the
// fingertip about the finger's root on the palm face towards the other side of the hand (0:
// HandGeometry's straight fingers). State: 6 + 2 = 8
// dimensions (the paper's ARMAR-III hand: 12).
// Plain data in, plain data out: no DDS.
#pragma once

#include <smx/perception/hand.h>
#include <smx/perception/rgbd_cloud.h>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace smx::hand_tracker {

// Pinhole intrinsics of the image in pixels: the perception layer's (defaults: a VGA Kinect).
using Intrinsics = perception::Intrinsics;

// The equivalent radius sqrt(area / π) (px) of the image of a sphere (centre in the camera frame, m).
double sphereRadiusPx(const Intrinsics& K, const Eigen::Vector3d& centre, double radius);

struct HandTrackerParams
{
    // III-A gives no particle count. The fingertip error keeps falling with more (README: 5.0 / 3.7 / 3.2 /
    // 2.8 mm median for 100 / 200 / 400 / 800) and the time grows linearly (1.8 / 2.6 / 4.3 / 7.6 ms per VGA
    // image on one core): 400 leaves most of the 20 ms budget to the collision detection beside it.
    int particles = 400;
    // III-A: "two iterations of simulated annealing are performed" on each image.
    int annealing_iterations = 2;
    // Annealing schedule (paper silent): iteration m of M rates with exp(β_m Σ ω_j q_j), β_m =
    // annealing_beta^(M−1−m) (the last one with the paper's p(z|s)), and adds noise scaled by
    // annealing_noise^m (coarse first, then finer).
    double annealing_beta = 0.5;
    double annealing_noise = 0.5;

    // III-A: "random Gaussian noise" (paper silent on σ): per image, in the camera frame. About the hand's
    // displacement between two frames of the approach with the FK jitter (5 mm: 0.1 s at 5 cm/s).
    double sigma_position = 0.004;   // m, per axis
    double sigma_rotation_deg = 1.5; // about a random axis through the palm origin (per-axis σ of the rotation vector)
    double sigma_finger_deg = 2.0;
    // Mono: on an image without the marker nothing fixes the palm's depth (the fingertips are a few px), so the
    // position noise along the viewing ray is scaled by this (1: isotropic as with the marker; README: measured).
    double depth_noise_without_marker = 0.25;
    // The first image (or after a loss): particles spread around the marker position / FK orientation with
    // these σ (larger: the marker's depth from its apparent size is the least certain).
    double init_sigma_position = 0.008; // m
    double init_sigma_rotation_deg = 3.0;
    double init_sigma_finger_deg = 4.0;

    // III-A: "only allowing particle configurations that are within an empirically determined interval
    // around the configuration obtained from forward kinematics and joint value sensor readings"
    // (interval not given). Chosen to hold the TabletopSimulator's hand_fk error (σ 2 cm per axis and a rotation
    // vector with σ 3° per axis, about the palm; README: choices): ±8 cm (4σ) per camera axis, 15° rotation away
    // from FK's (the rotation's angle is below 12° with 99.9 %), ±20° per finger DoF.
    double interval_position = 0.08;     // m, per camera-frame axis
    double interval_rotation_deg = 15.0; // angle of R·R_fk⁻¹
    double interval_finger_deg = 20.0;

    // III-A: p(z|s_i) = θ exp(Σ_j ω_j q_j(s_i)): the weights ω_1..ω_5 (not given in the paper). Every cue is
    // scaled to [0, 1] here (README: cues), so the weights say how many e-folds of probability a cue can add.
    std::array<double, 5> weights{8.0, 6.0, 6.0, 4.0, 4.0};

    // q1 = 1/d (III-A) with d in pixels, in units of marker_min_distance_px and d ≥ it, so that q1 ≤ 1. Mono:
    // d also counts the difference of the projected model marker's equivalent radius and the blob's, times
    // marker_radius_weight (the depth a second camera would give: 1 cm of depth at 1 m is 0.11 px of radius,
    // ×10 about 1 px; 0: the 2D distance only). Palm error 7.5 / 4.0 / 2.3 mm for 0 / 3 / 10 (README).
    double marker_min_distance_px = 1.0;
    double marker_radius_weight = 10.0;

    // Colours by chromaticity c/(R+G+B), which shading does not change (the simulator's tipColor
    // {30, 60, 220}: blue 0.71; markerColor {220, 30, 30}: red 0.79). The grasp scenes' red can {200, 40, 40}
    // has red chromaticity 0.71 and the blue distractor {40, 120, 200} blue 0.56: both below.
    double tip_chromaticity = 0.62;    // blue / (R+G+B) at least
    double marker_chromaticity = 0.75; // red / (R+G+B) at least
    int min_intensity = 40;            // R+G+B ≥ 3·min_intensity (dark pixels have no reliable colour)

    // Marker localisation: the largest red connected component within marker_search_px (plus the projected
    // interval) of the FK-predicted marker, of at least marker_min_area_px pixels.
    double marker_search_px = 20.0;
    int marker_min_area_px = 12;

    // Fingertip cues: q2, q3 on samples inside the projected fingertip disc, q4, q5 on samples on its contour.
    // Sobel gradients of the grey image; q4 = min(1, |g| / edge_saturation); q5 counts samples with |g| ≥
    // edge_min and uses |cos| of the angle between g and the contour normal.
    int contour_samples = 16;
    double edge_saturation = 200.0; // Sobel 3×3 units: a step of 50 grey levels gives 200
    double edge_min = 40.0;

    Intrinsics intrinsics;
    uint64_t seed = 1;
};

// One particle: the palm pose in the camera frame and the two finger angles (thumb, fingers), rad.
struct HandParticle
{
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
    std::array<double, 2> fingers{0.0, 0.0};

    Eigen::Isometry3d palm() const;
};

// The red wrist marker found in the image.
struct MarkerBlob
{
    bool found = false;
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero(); // px
    double radius_px = 0;                               // sqrt(area / π), the equivalent radius
    int area_px = 0;
    Eigen::Vector3d position = Eigen::Vector3d::Zero(); // camera frame, m: from centroid and apparent radius
};

// The five cues of III-A for one configuration, each in [0, 1], and the exponent Σ ω_j q_j.
struct CueValues
{
    std::array<double, 5> q{0, 0, 0, 0, 0};
    double exponent = 0;
};

struct TrackedHand
{
    bool tracked = false; // false: neither the marker nor any fingertip in view; palm etc. are FK's
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity(); // camera frame
    std::vector<Eigen::Vector3d> fingertips;                // camera frame; thumb first (HandGeometry order)
    std::array<double, 2> fingers{0.0, 0.0};                // thumb, fingers flexion, rad
    MarkerBlob marker;
    int tips_in_view = 0;     // fingertips of the FK configuration projecting into the image
    double best_exponent = 0; // max Σ ω_j q_j over the last iteration's particles
    double mean_exponent = 0; // its probability-weighted mean
    double effective_particles = 0;
    bool initialized = false; // this image (re)initialised the particles
    double ms = 0, preprocess_ms = 0, filter_ms = 0;
};

class HandTracker
{
  public:
    explicit HandTracker(const HandTrackerParams& params = {}, const perception::HandGeometry& hand = {});

    const HandTrackerParams& params() const { return params_; }
    void setParams(const HandTrackerParams& p);
    const perception::HandGeometry& hand() const { return hand_; }

    // One image (BGR CV_8UC3) with the forward-kinematics palm pose in the camera frame and the measured
    // finger angles (thumb, fingers; rad).
    TrackedHand track(const cv::Mat& bgr, const Eigen::Isometry3d& fkPalmInCamera,
                      const std::array<double, 2>& measuredFingers = {0.0, 0.0});
    // Forget the particles: the next image initialises them again.
    void reset();

    // The particles and their normalised weights after the last track().
    const std::vector<HandParticle>& particles() const { return particles_; }
    const std::vector<double>& weights() const { return weights_; }

    // Fingertip sphere centres (HandGeometry order) for a palm pose and finger angles: HandGeometry's
    // straight fingertips rotated about their roots on the palm face.
    std::vector<Eigen::Vector3d> fingertips(const Eigen::Isometry3d& palm, const std::array<double, 2>& fingers) const;

    // The cues of one configuration in one image (prepares the image as track() does; for tests).
    CueValues rate(const cv::Mat& bgr, const HandParticle& s, const Eigen::Isometry3d& fkPalmInCamera);

  private:
    struct Frame;
    void prepare(const cv::Mat& bgr, const Eigen::Isometry3d& fk, Frame& f) const;
    MarkerBlob findMarker(const Frame& f, const Eigen::Isometry3d& fk) const;
    CueValues cues(const Frame& f, const HandParticle& s) const;
    void perturb(HandParticle& s, double sp, double sr, double sf, double depthScale = 1.0);
    void clampToInterval(HandParticle& s) const;
    void resample();
    HandParticle weightedMean() const;

    HandTrackerParams params_;
    perception::HandGeometry hand_;
    std::mt19937_64 rng_;
    std::vector<HandParticle> particles_;
    std::vector<double> weights_;
    HandParticle fk_; // this image's FK configuration (the interval's centre)
    Eigen::Isometry3d lastFk_ = Eigen::Isometry3d::Identity();
    std::array<double, 2> lastFingers_{0.0, 0.0};
    bool haveParticles_ = false;
    std::vector<Eigen::Vector2d> discPattern_; // unit-disc sample offsets
};

} // namespace smx::hand_tracker
