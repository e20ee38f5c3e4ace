#include <smx/simulator/hand.h>

#include <cmath>
#include <limits>

namespace smx::simulator {

namespace {

Shape sphere(const Eigen::Vector3d& at, double r, const Color& c)
{
    Shape s;
    s.type = ShapeType::Sphere;
    s.radius = r;
    s.pose.position = at;
    s.color = c;
    return s;
}

// A cylinder from a to b (its local z along b − a).
Shape cylinder(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, const Color& c)
{
    Shape s;
    s.type = ShapeType::Cylinder;
    s.radius = r;
    s.height = std::max(1e-3, (b - a).norm());
    s.pose.position = 0.5 * (a + b);
    s.pose.orientation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), (b - a).normalized());
    s.color = c;
    return s;
}

} // namespace

std::vector<Shape> HandGeometry::handShapes() const
{
    std::vector<Shape> out;
    Shape palm;
    palm.type = ShapeType::Box;
    palm.size = palmSize;
    palm.pose.position = Eigen::Vector3d(-0.5 * palmSize.x(), 0, 0);
    palm.color = palmColor;
    out.push_back(palm);
    const std::vector<Eigen::Vector3d> tips = fingertips();
    for (const Eigen::Vector3d& tip : tips) {
        const Eigen::Vector3d base(-0.5 * palmSize.x(), tip.y(), tip.z()); // rooted inside the palm
        out.push_back(cylinder(base, tip, fingerRadius, fingerColor));
    }
    for (const Eigen::Vector3d& tip : tips)
        out.push_back(sphere(tip, tipRadius, tipColor));
    out.push_back(sphere(marker, markerRadius, markerColor));
    return out;
}

std::vector<Shape> HandGeometry::armShapes(const Eigen::Isometry3d& palm, const Eigen::Vector3d& shoulder) const
{
    const Eigen::Vector3d w = palm * wrist;
    const Eigen::Vector3d elbow = palm * (wrist - Eigen::Vector3d(forearmLength, 0, 0));
    std::vector<Shape> out{cylinder(w, elbow, forearmRadius, armColor), sphere(elbow, upperArmRadius, armColor)};
    if ((shoulder - elbow).norm() > 1e-3) out.push_back(cylinder(elbow, shoulder, upperArmRadius, armColor));
    return out;
}

bool HandGeometry::holds(const Eigen::Isometry3d& palm, const Eigen::Vector3d& point, double reach) const
{
    const Eigen::Vector3d p = palm.inverse() * point;
    return p.x() >= 0 && p.x() <= (reach > 0 ? reach : std::min(thumbLength, fingerLength)) && std::abs(p.y()) <= fingerY - fingerRadius &&
           std::abs(p.z()) <= 0.5 * palmSize.z();
}

int HandGeometry::partAt(const Eigen::Isometry3d& palm, const Eigen::Vector3d& point) const
{
    const Eigen::Vector3d p = palm.inverse() * point;
    if (p.x() < 0) return -1;
    const std::vector<Eigen::Vector3d> tips = fingertips();
    int best = -1;
    double bestDistance = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < tips.size(); ++i) {
        const double d = std::hypot(p.y() - tips[i].y(), p.z() - tips[i].z());
        if (d < bestDistance) bestDistance = d, best = static_cast<int>(i);
    }
    return bestDistance <= fingerRadius + tipRadius + 0.005 ? best : -1;
}

Eigen::Isometry3d forwardKinematicsError(std::mt19937_64& rng, double sigmaPosition, double sigmaRotation)
{
    std::normal_distribution<double> n(0.0, 1.0);
    const Eigen::Vector3d t(n(rng), n(rng), n(rng)), r(n(rng), n(rng), n(rng));
    Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
    e.translation() = sigmaPosition * t;
    const Eigen::Vector3d w = sigmaRotation * r;
    if (w.norm() > 0) e.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
    return e;
}

} // namespace smx::simulator
