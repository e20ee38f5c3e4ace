#include <smx/push_verifier/push_planning.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace smx::push_verifier {
namespace {

Eigen::Vector3f centroidOf(const RgbdCloud& cloud, const Hypothesis& h, size_t& valid)
{
    Eigen::Vector3f c = Eigen::Vector3f::Zero();
    valid = 0;
    for (uint32_t i : h.points) {
        if (i >= cloud.size() || !cloud.valid(i)) continue;
        c += cloud.point(i);
        ++valid;
    }
    return valid ? Eigen::Vector3f(c / float(valid)) : c;
}

// Projection on the plane perpendicular to `up`.
Eigen::Vector3f horizontal(const Eigen::Vector3f& v, const Eigen::Vector3f& up) { return v - v.dot(up) * up; }

}  // namespace

HypothesisInfo describeHypothesis(const RgbdCloud& cloud, const Hypothesis& h, const SelectionParams& p)
{
    HypothesisInfo info;
    info.id = h.id;
    const Eigen::Vector3f up = p.up.normalized();
    size_t valid = 0;
    info.centroid = centroidOf(cloud, h, valid);
    info.distance = (info.centroid - p.preferredPoint).norm();
    if (valid < p.minPoints) {
        info.reason = "too small";
        return info;
    }
    std::vector<uint8_t> member(cloud.size(), 0);
    info.top = -std::numeric_limits<float>::infinity();
    float radius = 0;  // horizontal extent of the hypothesis around its centroid
    for (uint32_t i : h.points) {
        if (i >= cloud.size() || !cloud.valid(i)) continue;
        member[i] = 1;
        info.top = std::max(info.top, cloud.point(i).dot(up));
        radius = std::max(radius, horizontal(cloud.point(i) - info.centroid, up).norm());
    }
    // Section III-A: compare with the height of the direct neighbourhood, a ring around the object.
    std::vector<float> ring;
    for (size_t i = 0; i < cloud.size(); ++i) {
        if (member[i] || !cloud.valid(i)) continue;
        const float r = horizontal(cloud.point(i) - info.centroid, up).norm();
        if (r <= radius + p.surroundRadius) ring.push_back(cloud.point(i).dot(up));
    }
    if (ring.empty()) {
        info.reason = "no surroundings seen";
        return info;
    }
    std::nth_element(ring.begin(), ring.begin() + ring.size() / 2, ring.end());
    info.surroundings = ring[ring.size() / 2];
    info.eligible = info.top - info.surroundings >= p.minRelativeHeight;
    if (!info.eligible) info.reason = "not higher than its surroundings";
    return info;
}

std::optional<size_t> chooseHypothesis(const RgbdCloud& cloud, const std::vector<Hypothesis>& hypotheses,
                                       const SelectionParams& p, const std::vector<uint32_t>& skip)
{
    std::optional<size_t> best;
    float bestDistance = std::numeric_limits<float>::infinity();
    for (size_t k = 0; k < hypotheses.size(); ++k) {
        if (std::find(skip.begin(), skip.end(), hypotheses[k].id) != skip.end()) continue;
        const HypothesisInfo info = describeHypothesis(cloud, hypotheses[k], p);
        if (info.eligible && info.distance < bestDistance) {
            bestDistance = info.distance;
            best = k;
        }
    }
    return best;
}

PushPlan planPush(const RgbdCloud& cloud, const Hypothesis& h, const PushParams& p)
{
    size_t valid = 0;
    const Eigen::Vector3f c = centroidOf(cloud, h, valid);
    if (valid == 0) throw std::invalid_argument("planPush: hypothesis " + std::to_string(h.id) + " has no valid points");
    const Eigen::Vector3f up = p.up.normalized();
    // Section III-B: toward a central point in front of the robot, over a fixed distance.
    Eigen::Vector3f d = horizontal(p.pushTarget - c, up);
    if (d.norm() < 0.02f) d = horizontal(p.fallbackDirection, up);
    d.normalize();
    const Eigen::Vector3f side = up.cross(d);
    float back = std::numeric_limits<float>::infinity(), backAll = back;
    float bottom = std::numeric_limits<float>::infinity(), top = -bottom;
    for (uint32_t i : h.points) {
        if (i >= cloud.size() || !cloud.valid(i)) continue;
        const Eigen::Vector3f q = cloud.point(i) - c;
        backAll = std::min(backAll, q.dot(d));
        if (std::abs(q.dot(side)) <= p.lateralBand) back = std::min(back, q.dot(d));
        bottom = std::min(bottom, q.dot(up));
        top = std::max(top, q.dot(up));
    }
    if (!std::isfinite(back)) back = backAll;
    const float height = bottom + std::min(p.contactHeight, 0.5f * (top - bottom));  // relative to the centroid
    PushPlan plan;
    plan.direction = d;
    plan.contact = c + (back - p.approach) * d + height * up;
    plan.distance = p.distance;
    plan.speed = p.speed;
    return plan;
}

}  // namespace smx::push_verifier
