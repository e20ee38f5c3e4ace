// Plain RGB-D point data for the verification-by-pushing algorithms (no DDS, no PCL): the perception
// layer's RgbdCloud, and what the analysis derives from it.
#pragma once

#include <smx/perception/rgbd_cloud.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace smx::push_verifier {

// The perception layer's cloud (organized when height > 1, NaN xyz: no measurement).
using RgbdCloud = perception::RgbdCloud;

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
