// The hand's geometry as the simulator renders it and the hand tracker predicts it: ARMAR-III's hand as
// the visual collision detection paper shows it (Schiebener, Vahrenkamp, Asfour, section III-A): a palm,
// a thumb opposing the other fingers, blue fingertips and a red spherical marker on the wrist. Header
// only, Eigen only (smx_perception_hand). The simulator's smx::simulator::HandGeometry adds the colours,
// the arm and the shapes it renders and collides.
//
// The hand frame H is the "palm" pose of smx::msg::HandPose:
//   origin  the centre of the palm's inner face;
//   +x      the approach direction, along which thumb and fingers point;
//   +y      from the thumb towards the fingers;
//   +z      x × y (the back of the hand's "up" in a side grasp from the right).
// Every number below is in metres in H; a tracker predicts fingertips and marker from a palm pose with
// fingertips(palm) and markerCentre(palm).
#pragma once

#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace smx::perception {

struct HandGeometry
{
    Eigen::Vector3d palmSize{0.03, 0.11, 0.09};      // box behind the origin: x from −0.03 to 0
    double fingerY = 0.05;                           // |y| of the thumb (−y) and finger (+y) axes
    std::vector<double> fingerZ{0.025, 0.0, -0.025}; // z of the fingers' axes: three fingers
    double thumbZ = 0.0;
    double fingerLength = 0.075; // from the palm face to the fingertip sphere's centre, along +x
    double thumbLength = 0.065;
    double fingerRadius = 0.009;               // finger cylinders
    double tipRadius = 0.011;                  // fingertip spheres (blue)
    Eigen::Vector3d marker{-0.035, 0.0, 0.06}; // wrist marker centre (red sphere)
    double markerRadius = 0.02;

    size_t fingers() const { return fingerZ.size() + 1; } // the thumb included

    // Fingertip sphere centres in H: index 0 the thumb, then the fingers in the order of fingerZ
    // (the same order as HandPose.fingertips).
    std::vector<Eigen::Vector3d> fingertips() const
    {
        std::vector<Eigen::Vector3d> tips;
        tips.emplace_back(thumbLength, -fingerY, thumbZ);
        for (double z : fingerZ)
            tips.emplace_back(fingerLength, fingerY, z);
        return tips;
    }
    // The same for a palm pose in some frame (world, camera): the points in that frame.
    std::vector<Eigen::Vector3d> fingertips(const Eigen::Isometry3d& palm) const
    {
        std::vector<Eigen::Vector3d> tips = fingertips();
        for (auto& t : tips)
            t = palm * t;
        return tips;
    }
    Eigen::Vector3d markerCentre(const Eigen::Isometry3d& palm) const { return palm * marker; }
};

} // namespace smx::perception
