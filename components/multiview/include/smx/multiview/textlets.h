// 3D textlets (Mustafa et al., section III-D, eq. 3): small flat surface patches with a position, a
// normal and a colour. The paper places them at 2D textlets, "a primitive feature extracted through
// local filtering of images" whose filter it does not give; the substitute here: the object's points
// binned into cubic cells (1 cm), one textlet per cell with enough points whose plane fit is flat --
// the position the cell's centroid, the normal the fit's (turned toward the camera), the colour the mean.
#pragma once

#include <smx/multiview/color.h>

#include <Eigen/Geometry>

#include <vector>

namespace smx::multiview {

struct ColoredPoint
{
    Eigen::Vector3f position = Eigen::Vector3f::Zero();
    Rgb color = Rgb::Zero();
};

struct Textlet // eq. 3: (p_i, n_i, c_i)
{
    Eigen::Vector3f position = Eigen::Vector3f::Zero();
    Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
    Rgb color = Rgb::Zero();
};

struct TextletParams
{
    float patch_size = 0.01f;  // m, the cells' edge ("small, flat local surface patches")
    int min_points = 6;        // a cell with fewer gives no textlet
    float max_flatness = 0.05f; // smallest eigenvalue / their sum above this: not flat, no textlet
};

// Textlets of one view's object points; normals turned toward `viewpoint` (the camera, same frame).
// Throws std::invalid_argument for a patch size that is not positive.
std::vector<Textlet> extractTextlets(const std::vector<ColoredPoint>& points, const Eigen::Vector3f& viewpoint,
                                     const TextletParams& params = {});

// The textlets moved by a camera's pose (camera -> common frame): views are merged this way.
std::vector<Textlet> transformed(const std::vector<Textlet>& textlets, const Eigen::Isometry3f& pose);

} // namespace smx::multiview
