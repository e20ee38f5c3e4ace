// The simulated hand and arm of the TabletopSimulator: the perception layer's hand geometry
// (smx/perception/hand.h: ARMAR-III's hand as the visual collision detection paper shows it, Schiebener,
// Vahrenkamp, Asfour, section III-A, and the hand frame H) with the colours, the arm and the shapes the
// simulator renders and collides. Every number below is in metres in H.
#pragma once

#include <smx/perception/hand.h>
#include <smx/simulator/scene.h>

#include <random>
#include <vector>

namespace smx::simulator {

// Ground-truth labels reserved for the hand (palm, fingers, fingertips, marker) and the arm. Scene
// object ids must stay below them.
constexpr uint32_t kHandLabel = 65534;
constexpr uint32_t kArmLabel = 65535;

struct HandGeometry : perception::HandGeometry
{
    // The arm (rendered only, no collision shape): a forearm from the wrist back along −x, an elbow
    // sphere, an upper arm from the elbow to the shoulder (a point in the world, out of view).
    Eigen::Vector3d wrist{-0.03, 0.0, 0.0};
    double forearmLength = 0.25;
    double forearmRadius = 0.035;
    double upperArmRadius = 0.04;

    Color palmColor{70, 70, 75};
    Color fingerColor{105, 105, 110};
    Color tipColor{30, 60, 220};
    Color markerColor{220, 30, 30};
    Color armColor{165, 165, 170};

    // The hand's primitives with poses in H: palm box, finger cylinders (axis along x), fingertip
    // spheres, marker sphere. These are also its collision shapes.
    std::vector<Shape> handShapes() const;
    // The arm's primitives in the world for a palm pose in the world.
    std::vector<Shape> armShapes(const Eigen::Isometry3d& palm, const Eigen::Vector3d& shoulder) const;

    // The grasp success test: `point` (an object's centre of mass, same frame as `palm`) lies between
    // thumb and fingers, within reach of both: in H, 0 ≤ x ≤ min(thumbLength, fingerLength),
    // |y| ≤ fingerY − fingerRadius and |z| ≤ palmSize.z / 2. (An object pushed ahead by a fingertip
    // ends with its centre at about the fingertips, x ≈ 0.08–0.10 m: not held.)
    // `reach` > 0 replaces min(thumbLength, fingerLength) as the bound on x (smx eval's looser test:
    // the fingers' reach).
    bool holds(const Eigen::Isometry3d& palm, const Eigen::Vector3d& point, double reach = -1) const;

    // Which part a point (same frame as `palm`) on the hand is nearest to: a finger index as in
    // fingertips() (0 the thumb), or -1 for the palm and marker.
    int partAt(const Eigen::Isometry3d& palm, const Eigen::Vector3d& point) const;
};

// A systematic forward kinematics error E of the palm pose (palm_fk = palm · E, in the hand frame, so its
// rotation turns the hand about the palm): translation N(0, sigmaPosition) and a rotation vector
// N(0, sigmaRotation) rad per axis. Drawn once per grasp by the simulator's hand_fk.
Eigen::Isometry3d forwardKinematicsError(std::mt19937_64& rng, double sigmaPosition, double sigmaRotation);

} // namespace smx::simulator
