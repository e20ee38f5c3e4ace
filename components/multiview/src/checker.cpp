#include <smx/multiview/checker.h>

#include <cmath>

namespace smx::multiview {

std::array<Eigen::Vector3f, 24> checkerPatchCentres(const CheckerPlacement& c)
{
    const Eigen::Vector2f toward(std::cos(c.yaw), std::sin(c.yaw)), side(-toward.y(), toward.x());
    std::array<Eigen::Vector3f, 24> out;
    for (int p = 0; p < 24; ++p) {
        const float col = static_cast<float>(p % 6) - 2.5f, row = static_cast<float>(p / 6) - 1.5f;
        const Eigen::Vector2f at = c.centre + c.pitch * col * side - c.pitch * row * toward;
        out[static_cast<size_t>(p)] = Eigen::Vector3f(at.x(), at.y(), c.thickness);
    }
    return out;
}

CheckerMeasurement measureChecker(const std::vector<ColoredPoint>& points, const Eigen::Isometry3f& camera_pose,
                                  const CheckerPlacement& c, const CheckerMeasureParams& q)
{
    CheckerMeasurement m;
    const std::array<Eigen::Vector3f, 24> centres = checkerPatchCentres(c);
    const Eigen::Vector2f toward(std::cos(c.yaw), std::sin(c.yaw)), side(-toward.y(), toward.x());
    const float half = 0.5f * q.inner * c.patch, reach = c.pitch * 3.5f;
    const Eigen::Vector2f middle = c.centre;
    std::array<Eigen::Vector3d, 24> sum;
    sum.fill(Eigen::Vector3d::Zero());
    for (const ColoredPoint& pt : points) {
        const Eigen::Vector3f w = camera_pose * pt.position;
        if (!w.allFinite() || std::abs(w.z() - c.thickness) > q.height || (w.head<2>() - middle).norm() > reach) continue;
        const Eigen::Vector2f d = w.head<2>() - middle;
        // The patch's row and column from the point's offset along the checker's axes.
        const float col = std::round(d.dot(side) / c.pitch + 2.5f), row = std::round(-d.dot(toward) / c.pitch + 1.5f);
        if (col < 0 || col > 5 || row < 0 || row > 3) continue;
        const size_t p = static_cast<size_t>(row * 6 + col);
        const Eigen::Vector2f off = w.head<2>() - centres[p].head<2>();
        if (std::abs(off.dot(side)) > half || std::abs(off.dot(toward)) > half) continue;
        sum[p] += pt.color.cast<double>();
        ++m.points[p];
    }
    int unseen = 0;
    for (size_t p = 0; p < 24; ++p) {
        if (m.points[p] < q.min_points) ++unseen;
        m.patches[p] = m.points[p] > 0 ? Rgb((sum[p] / m.points[p]).cast<float>()) : Rgb(Rgb::Zero());
    }
    if (unseen > 0) {
        m.reason = std::to_string(unseen) + " of 24 patches with fewer than " + std::to_string(q.min_points) +
                   " points (out of view or covered)";
        return m;
    }
    // The checker must look like one: its patches' grey levels correlate with the reference's.
    Eigen::Matrix<double, 24, 1> a, b;
    for (size_t p = 0; p < 24; ++p) {
        a[static_cast<Eigen::Index>(p)] = m.patches[p].mean();
        b[static_cast<Eigen::Index>(p)] = checkerReference()[p].mean();
    }
    a.array() -= a.mean();
    b.array() -= b.mean();
    const double r = a.norm() > 1e-9 ? a.dot(b) / (a.norm() * b.norm()) : 0;
    if (r < q.min_correlation) {
        m.reason = "the patches' grey levels do not follow the checker's (correlation " + std::to_string(r).substr(0, 5) +
                   " < " + std::to_string(q.min_correlation).substr(0, 4) + ")";
        return m;
    }
    m.found = true;
    return m;
}

} // namespace smx::multiview
