#include <smx/grasp/correction.h>

#include <cmath>
#include <stdexcept>

namespace smx::grasp {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The direction from the hand centre to the fingertip, projected into the plane perpendicular to
// the approach (section IV-B), unit length.
Eigen::Vector3d lateral(const Eigen::Vector3d& palm, const Eigen::Vector3d& approach, const Eigen::Vector3d& fingertip)
{
    const Eigen::Vector3d a = approach.normalized();
    const Eigen::Vector3d r = fingertip - palm;
    const Eigen::Vector3d d = r - r.dot(a) * a;
    if (d.norm() < 1e-6) throw std::invalid_argument("the colliding fingertip lies on the approach axis: no direction to correct towards");
    return d.normalized();
}

}  // namespace

const char* toString(Strategy s)
{
    switch (s) {
    case Strategy::RandomRotation: return "random_rotation";
    case Strategy::Translation: return "translation";
    case Strategy::Rotation: return "rotation";
    case Strategy::Combined: return "combined";
    }
    return "?";
}

Strategy strategyFromString(const std::string& s)
{
    for (Strategy k : {Strategy::RandomRotation, Strategy::Translation, Strategy::Rotation, Strategy::Combined}) {
        if (s == toString(k)) return k;
    }
    throw std::invalid_argument("unknown strategy '" + s + "' (known: random_rotation, translation, rotation, combined)");
}

Offset correctiveOffset(Strategy s, const Eigen::Vector3d& palm, const Eigen::Vector3d& approach,
                        const Eigen::Vector3d& fingertip, const CorrectionParams& p, std::mt19937& rng)
{
    Offset o;
    if (s == Strategy::RandomRotation) {
        // IV-B baseline: a random rotation (axis uniform on the sphere) of random_rotation_deg.
        std::normal_distribution<double> n(0.0, 1.0);
        Eigen::Vector3d axis;
        do axis = Eigen::Vector3d(n(rng), n(rng), n(rng));
        while (axis.norm() < 1e-9);
        o.rotation = axis.normalized() * p.random_rotation_deg * kDeg;
        return o;
    }
    const Eigen::Vector3d a = approach.normalized();
    const Eigen::Vector3d d = lateral(palm, a, fingertip);
    // IV-B: rotation about the axis perpendicular to the approach and to the direction palm → finger.
    // About u = a × d a fingertip ahead of the palm (r = s·a + t·d, s > 0) moves by θ·(s·d − t·a):
    // outwards and back, away from the object it ran into.
    const Eigen::Vector3d u = a.cross(d).normalized();
    switch (s) {
    case Strategy::Translation: o.translation = p.translation_m * d; break;
    case Strategy::Rotation: o.rotation = p.rotation_deg * kDeg * u; break;
    case Strategy::Combined:
        o.rotation = p.combined_rotation_deg * kDeg * u;
        o.translation = p.combined_translation_m * d;
        break;
    case Strategy::RandomRotation: break;
    }
    return o;
}

Eigen::Isometry3d applyOffset(const Eigen::Isometry3d& pose, const Offset& o, double fraction,
                              const Eigen::Vector3d& pivot)
{
    Eigen::Isometry3d out = pose;
    const double angle = o.rotation.norm() * fraction;
    const Eigen::Vector3d c = pose * pivot; // the pivot in the world
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (angle > 0) R = Eigen::AngleAxisd(angle, o.rotation.normalized()).toRotationMatrix();
    out.linear() = R * pose.linear();
    out.translation() = c + R * (pose.translation() - c) + fraction * o.translation;
    return out;
}

std::vector<Eigen::Isometry3d> retreat(const Eigen::Isometry3d& hand, const Eigen::Vector3d& approach,
                                       const Offset& o, const CorrectionParams& p)
{
    const Eigen::Vector3d a = approach.normalized();
    Eigen::Isometry3d back = hand;
    back.translation() -= p.retreat_m * a; // straight back, so as not to disturb the object more
    Eigen::Isometry3d more = applyOffset(back, o, 0.5, p.pivot);
    more.translation() -= p.retreat_m * a; // the reaction already in effect before approaching again
    return {back, more};
}

}  // namespace smx::grasp
