// CameraView messages <-> smx_multiview's plain data, for the multi-view components (header-only).
#pragma once

#include <smx/perception/eigen.h>
#include <smx/msg/types.h>
#include <smx/multiview/textlets.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::multiview {

// Throws std::invalid_argument naming the field when the cloud's arrays do not match width x height.
inline void checkView(const msg::CameraView& m)
{
    const size_t n = size_t(m.width()) * m.height();
    if (m.xyz().size() != 3 * n)
        throw std::invalid_argument("xyz holds " + std::to_string(m.xyz().size()) + " floats, 3 x width x height = " + std::to_string(3 * n));
    if (m.rgb().size() != 3 * n)
        throw std::invalid_argument("rgb holds " + std::to_string(m.rgb().size()) + " bytes, 3 x width x height = " + std::to_string(3 * n));
}

// The view's valid points (camera frame) and their colours.
inline std::vector<ColoredPoint> viewPoints(const msg::CameraView& m)
{
    std::vector<ColoredPoint> out;
    const size_t n = m.xyz().size() / 3;
    out.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const Eigen::Vector3f p(m.xyz()[3 * i], m.xyz()[3 * i + 1], m.xyz()[3 * i + 2]);
        if (!p.allFinite()) continue;
        out.push_back({p, Rgb(m.rgb()[3 * i], m.rgb()[3 * i + 1], m.rgb()[3 * i + 2])});
    }
    return out;
}

inline Eigen::Isometry3f cameraPose(const msg::CameraView& m) { return perception::toEigen(m.camera_pose()).cast<float>(); }

} // namespace smx::multiview
