// The colour checker in a camera's view (Mustafa et al., section III-C: "a standard colour checker with 24
// colour patches is placed in the view of each camera"): where its patches lie on the table (a fixed part of
// the work cell, measured once, like the cameras' extrinsics), and their mean colours measured from a view.
#pragma once

#include <smx/multiview/color.h>
#include <smx/multiview/textlets.h>

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace smx::multiview {

// A 6 x 4 checker lying on the table (world z = 0 its underside): `centre` its middle, `yaw` the direction
// of `toward` (cos yaw, sin yaw), pointing at the camera it faces; patch p in row p / 6 (row 0 nearest that
// camera) and column p % 6, columns running along `toward` turned by +90 degrees.
struct CheckerPlacement
{
    Eigen::Vector2f centre = Eigen::Vector2f::Zero(); // world, m
    float yaw = 0;                                    // rad: toward the camera, about world z
    float pitch = 0.025f;                             // m: patch centre to patch centre
    float patch = 0.022f;                             // m: a patch's edge
    float thickness = 0.002f;                         // m: its top above the table
};

// The 24 patch centres (world, on the patches' top).
std::array<Eigen::Vector3f, 24> checkerPatchCentres(const CheckerPlacement& placement);

struct CheckerMeasurement
{
    bool found = false;
    std::string reason;            // when not found: what was missing or wrong
    CheckerPatches patches{};      // mean colour of each patch's points
    std::array<int, 24> points{};  // points averaged per patch
};

struct CheckerMeasureParams
{
    float inner = 0.7f;        // of a patch's edge: the central square averaged (its border is mixed pixels)
    float height = 0.006f;     // m: points up to this far from the patches' top count
    int min_points = 6;        // a patch with fewer is not seen
    float min_correlation = 0.8f; // the patches' grey against the reference's (a bare table: none)
};

// The patches' colours from one view (points in the camera frame, `camera_pose` camera -> world). Not found,
// with the reason, when a patch has too few points (out of view, covered) or the greys do not follow the
// reference's pattern (no checker there: the table's colour everywhere).
CheckerMeasurement measureChecker(const std::vector<ColoredPoint>& points, const Eigen::Isometry3f& camera_pose,
                                  const CheckerPlacement& placement, const CheckerMeasureParams& params = {});

} // namespace smx::multiview
