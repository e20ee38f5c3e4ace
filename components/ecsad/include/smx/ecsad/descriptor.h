// ECSAD, the Equivalent Circumference Surface Angle Descriptor (Jørgensen, Buch, Kraft, "Geometric
// Edge Description and Classification in Point Cloud Data with Application to 3D Object Recognition",
// in the deliverable's section 2.5; its section 3 is the specification). One point at a time on plain
// data (Eigen): the local reference frame, the spatial bins, the per-bin angles, the interpolation of
// empty bins, the sums of opposing bins, the concave flip, the refinement of the edge direction and the
// curvature estimate. The PCL-style class over whole clouds is in ecsad_estimation.h. The choices where
// the text leaves room are in components/ecsad/README.md.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace smx::ecsad {

struct EcsadParams
{
    // Section 3, "Spatial Decomposition": four radial levels ("a good compromise between specificity and
    // robustness"), six equiangular azimuth bins of 60 deg at the first, six more at each further level:
    // 6, 12, 18, 24 bins, (6 + 12 + 18 + 24) / 2 = 30 values.
    int radial_levels = 4;
    int first_level_azimuth_bins = 6;
};

// Throws std::invalid_argument for fewer than 1 level or an odd / non-positive first-level bin count.
void checkParams(const EcsadParams& params);
// Azimuth bins at radial level l (0-based): first_level_azimuth_bins * (l + 1).
int azimuthBins(const EcsadParams& params, int level);
// All spatial bins (60) and the descriptor's length, half of them (30).
size_t binCount(const EcsadParams& params);
size_t descriptorSize(const EcsadParams& params);

// The local reference frame: x the edge direction, z the normal, y = z x x.
struct LocalFrame
{
    Eigen::Vector3f x = Eigen::Vector3f::UnitX();
    Eigen::Vector3f y = Eigen::Vector3f::UnitY();
    Eigen::Vector3f z = Eigen::Vector3f::UnitZ();
};

// Section 3, "Reference Frame Estimation": the eigenvectors of the scatter matrix of the support (about
// its centroid) of the largest and smallest eigenvalue are x and z; y = z x x. Throws
// std::invalid_argument for fewer than 3 points.
LocalFrame scatterFrame(const std::vector<Eigen::Vector3f>& support);

// Per spatial bin (level by level, azimuth from x towards y): the mean angle between the normal z and
// the directions from the centre to the bin's points, and how many points fell in it. Points at the
// centre or at or beyond the radius are left out.
struct BinAngles
{
    std::vector<float> angle; // radians, 0..pi; 0 where count is 0 until interpolated
    std::vector<int> count;
};
BinAngles binAngles(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support, float radius,
                    const LocalFrame& frame, const EcsadParams& params = {});

// Section 3: empty bins from "up to five neighbor bins: one at a lower radial level, two next to the bin at
// the same radial level, and the two closest at a higher radial level", the latter four only when they
// hold points; from the centre outwards; below the first level the angle is "defined as zero".
void interpolateEmptyBins(BinAngles& bins, const EcsadParams& params = {});

// Section 3, "Description Using Sum of Angles": per level, bin i plus bin i + n/2 (azimuths pi apart),
// i < n/2; 3 + 6 + 9 + 12 = 30 values, level by level.
std::vector<float> angleSums(const BinAngles& bins, const EcsadParams& params = {});

// Section 3, "Reference Frame Refinement and Curvature Estimate": the sums as a local 2D map, entry
// (pi - sum) * rho (cos theta, sin theta) at the bin pair's azimuth theta and normalized radius rho
// = (l + 1/2) / levels; its second-moment matrix. The in-plane eigenvector of the smallest eigenvalue is
// the refined edge direction (in the frame's x-y coordinates), the largest eigenvalue the curvature.
struct AngleMap
{
    Eigen::Vector2f edge_direction = Eigen::Vector2f::UnitX();
    float largest_eigenvalue = 0;
    float smallest_eigenvalue = 0;
};
AngleMap angleMap(const std::vector<float>& sums, const EcsadParams& params = {});

struct Ecsad
{
    std::vector<float> values; // the 30 angle sums, radians, after the concave flip and the refinement
    LocalFrame frame;          // after the flip and the refinement
    float curvature = 0;       // the largest eigenvalue of the angle map
    bool concave_flipped = false;
};

// The whole of section 3 for one point: frame, bins, interpolation, sums, the concave flip (the mean of
// the sums above pi: y and z negated, recomputed), the refinement of x and the recomputation. Throws
// std::invalid_argument for fewer than 3 support points or a radius that is not positive.
Ecsad describe(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support, float radius,
               const EcsadParams& params = {});

// The sums of the same bins with a given frame (bins, interpolation, sums): what describe computes after
// each change of the frame; exposed for tests (x flipped gives the same sums).
std::vector<float> describeInFrame(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support,
                                   float radius, const LocalFrame& frame, const EcsadParams& params = {});

} // namespace smx::ecsad
