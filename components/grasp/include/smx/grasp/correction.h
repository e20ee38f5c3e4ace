// Corrective reactions to a premature collision during grasping: Schiebener, Vahrenkamp, Asfour,
// "Visual Collision Detection for Corrective Movements during Grasping on a Humanoid Robot",
// section IV-B, with the magnitudes of section V. Plain data: poses in one (world) frame.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace smx::grasp {

enum class Strategy
{
    RandomRotation, // the baseline: a random rotation
    Translation,    // towards the colliding finger, in the plane perpendicular to the approach
    Rotation,       // turning the colliding finger away from the object
    Combined,       // a smaller rotation plus a smaller translation
};
const char* toString(Strategy s);
// "random_rotation", "translation", "rotation", "combined"; throws std::invalid_argument naming them.
Strategy strategyFromString(const std::string& s);

struct CorrectionParams
{
    double retreat_m = 0.02;             // IV-B: retreat 2 cm straight back, then another 2 cm
    double random_rotation_deg = 25;     // V: the baseline's random rotation of 25°
    double translation_m = 0.025;        // V: translation of 25 mm towards the finger
    double rotation_deg = 25;            // V: 25° turning the finger away
    double combined_rotation_deg = 15;   // V: "orientation changed by 15° and the position by 10 mm"
    double combined_translation_m = 0.010;
    // The point of the hand (in its own frame H, x along the approach) the rotations turn it about. IV-B
    // says "rotate the hand", not about what: (0, 0, 0) the palm (H's origin, the default); the grasp
    // centre (the midpoint of the thumb's tip and the fingers' tips; smx eval visual-collision --pivot)
    // keeps an object that sat between them there, where a turn about the palm carries the fingers' space sideways by
    // sin(25°) x their length.
    Eigen::Vector3d pivot = Eigen::Vector3d::Zero(); // m, in H
};

// A corrective offset about the hand centre: rotation (axis times angle, radians) and translation,
// both in the world frame.
struct Offset
{
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    Eigen::Vector3d rotation = Eigen::Vector3d::Zero();
};

// The offset for a collision of the fingertip at `fingertip` (world), the hand centre at `palm`,
// approaching along `approach` (unit, world). `rng` is used by the random strategy only.
// Throws std::invalid_argument when the fingertip lies on the approach axis (no direction to it).
Offset correctiveOffset(Strategy s, const Eigen::Vector3d& palm, const Eigen::Vector3d& approach,
                        const Eigen::Vector3d& fingertip, const CorrectionParams& p, std::mt19937& rng);

// `pose` with `fraction` of the offset applied: rotated about pose * pivot (the pivot in the pose's own
// frame; zero: its position), then translated.
Eigen::Isometry3d applyOffset(const Eigen::Isometry3d& pose, const Offset& o, double fraction = 1.0,
                              const Eigen::Vector3d& pivot = Eigen::Vector3d::Zero());

// IV-B, the reaction's two retreat waypoints from the hand pose at the collision: 2 cm straight back
// along the approach, then 2 cm more with half of the offset applied.
std::vector<Eigen::Isometry3d> retreat(const Eigen::Isometry3d& hand, const Eigen::Vector3d& approach,
                                       const Offset& o, const CorrectionParams& p);

}  // namespace smx::grasp
