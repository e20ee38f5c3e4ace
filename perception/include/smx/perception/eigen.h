// smx geometry messages ⇄ Eigen (header-only): Vector3, Quaternion, Pose.
#pragma once

#include <smx/msg/types.h>

#include <Eigen/Geometry>

namespace smx::perception {

inline Eigen::Vector3d toEigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

inline msg::Vector3 toMsg(const Eigen::Vector3d& v)
{
    msg::Vector3 m;
    m.x(v.x());
    m.y(v.y());
    m.z(v.z());
    return m;
}

// A pose message as a rigid transform; the quaternion is normalized (a zero one gives identity).
inline Eigen::Isometry3d toEigen(const msg::Pose& p)
{
    const auto& q = p.orientation();
    Eigen::Quaterniond e(q.w(), q.x(), q.y(), q.z());
    if (e.norm() < 1e-12) e = Eigen::Quaterniond::Identity();
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = e.normalized().toRotationMatrix();
    T.translation() = toEigen(p.position());
    return T;
}

inline msg::Pose toMsg(const Eigen::Isometry3d& T)
{
    const Eigen::Quaterniond e(T.rotation());
    msg::Quaternion q;
    q.x(e.x());
    q.y(e.y());
    q.z(e.z());
    q.w(e.w());
    msg::Pose p;
    p.position(toMsg(Eigen::Vector3d(T.translation())));
    p.orientation(q);
    return p;
}

}  // namespace smx::perception
