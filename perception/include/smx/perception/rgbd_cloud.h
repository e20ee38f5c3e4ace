// One plain-data organized RGB-D cloud and the pinhole intrinsics of its camera, shared by the
// components that take clouds as plain data (the push verification's analysis, the TUM RGB-D folder
// reader) and by the tools that feed them (issue 28 item 3). No DDS, no messages, no PCL: Eigen only.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace smx::perception {

// Pinhole intrinsics, px: u = fx x / z + cx, v = fy y / z + cy (camera frame: x right, y down, z
// forward). Defaults: the Kinect's (TUM RGB-D's "ROS default" calibration, the simulator's camera).
struct Intrinsics
{
    double fx = 525.0, fy = 525.0;
    double cx = 319.5, cy = 239.5;

    // The pixel of camera-frame point p; false for points at or behind z = 1 cm.
    bool project(const Eigen::Vector3d& p, Eigen::Vector2d& px) const
    {
        if (p.z() <= 0.01) return false;
        px = {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
        return true;
    }
};

// Organized when height > 1: point i is pixel (i % width, i / width). NaN xyz: no measurement.
struct RgbdCloud
{
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> xyz;   // 3 per point, metres, camera frame
    std::vector<uint8_t> rgb; // 3 per point, r g b

    size_t size() const { return xyz.size() / 3; }
    bool organized() const { return height > 1; }
    Eigen::Vector3f point(size_t i) const { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }
    bool valid(size_t i) const
    {
        return std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) && std::isfinite(xyz[3 * i + 2]);
    }
    // Normalized RGB (r, g, b) / (r + g + b), as the push verification's colour distance uses (its paper,
    // section IV-A); (1/3, 1/3, 1/3) for black.
    Eigen::Vector3f normalizedRgb(size_t i) const
    {
        const float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
        const float sum = r + g + b;
        if (sum <= 0) return Eigen::Vector3f::Constant(1.0f / 3.0f);
        return {r / sum, g / sum, b / sum};
    }
};

// A copy as an RgbdCloud of any cloud that has these four members (a simulator::RenderedCloud).
template <class Cloud>
RgbdCloud rgbdCopy(const Cloud& c)
{
    RgbdCloud r;
    r.width = c.width;
    r.height = c.height;
    r.xyz = c.xyz;
    r.rgb = c.rgb;
    return r;
}

}  // namespace smx::perception
