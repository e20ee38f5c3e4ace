// Plain RGB-D point data for the verification-by-pushing algorithms (no DDS, no PCL).
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace smx::push_verifier {

// Organized when height > 1: point i is pixel (i % width, i / width). NaN xyz: no measurement.
struct RgbdCloud
{
    uint32_t width = 0;
    uint32_t height = 0;
    std::vector<float> xyz;   // 3 per point, metres
    std::vector<uint8_t> rgb; // 3 per point

    size_t size() const { return xyz.size() / 3; }
    bool organized() const { return height > 1; }
    Eigen::Vector3f point(size_t i) const { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }
    bool valid(size_t i) const
    {
        return std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) && std::isfinite(xyz[3 * i + 2]);
    }
    // Normalized RGB (r, g, b) / (r + g + b), as the paper's colour distance uses (section IV-A).
    Eigen::Vector3f normalizedRgb(size_t i) const
    {
        const float r = rgb[3 * i], g = rgb[3 * i + 1], b = rgb[3 * i + 2];
        const float sum = r + g + b;
        if (sum <= 0) return Eigen::Vector3f::Constant(1.0f / 3.0f);
        return {r / sum, g / sum, b / sum};
    }
};

// The pinhole projection of an organized cloud (u = fx x / z + cx, v = fy y / z + cy), fitted by
// least squares to its valid points; ok = false for unorganized clouds or too few points.
struct Pinhole
{
    double fx = 0, fy = 0, cx = 0, cy = 0;
    bool ok = false;
    // Pixel of a point in front of the camera; false when it falls outside the image.
    bool project(const Eigen::Vector3f& q, uint32_t width, uint32_t height, uint32_t& u, uint32_t& v) const
    {
        if (!ok || !(q.z() > 0)) return false;
        const double uf = fx * q.x() / q.z() + cx, vf = fy * q.y() / q.z() + cy;
        if (!(uf > -0.5 && vf > -0.5 && uf < width - 0.5 && vf < height - 0.5)) return false;
        u = uint32_t(uf + 0.5);
        v = uint32_t(vf + 0.5);
        return true;
    }
};
Pinhole fitPinhole(const RgbdCloud& c);

// An object hypothesis: points (indices into a cloud) believed to form one object.
struct Hypothesis
{
    uint32_t id = 0;
    std::vector<uint32_t> points;
    size_t confirmed = 0;  // the first `confirmed` points were verified by an earlier push
};

}  // namespace smx::push_verifier
