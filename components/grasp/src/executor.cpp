#include <smx/grasp/executor.h>

#include <fmt/format.h>

namespace smx::grasp {

Executor::Executor(const ExecutorParams& p) : p_(p), rng_(p.seed) {}

Motion Executor::start(const Eigen::Isometry3d& pregrasp, const Eigen::Isometry3d& grasp,
                       const std::optional<Eigen::Isometry3d>& object)
{
    object_ = object;
    objectNow_ = object.value_or(Eigen::Isometry3d::Identity());
    pregrasp_ = objectNow_.inverse() * pregrasp; // world when there is no object
    grasp_ = objectNow_.inverse() * grasp;
    const Eigen::Vector3d d = grasp.translation() - pregrasp.translation();
    approach_ = d.norm() > 1e-9 ? d.normalized() : Eigen::Vector3d(grasp.linear().col(0));
    corrections_.clear();
    collisions_ = 0;
    success_ = false;
    reached_ = false;
    message_.clear();
    phase_ = Phase::Approaching;
    return {pregrasp, grasp, true};
}

void Executor::onObject(const Eigen::Isometry3d& object)
{
    if (object_) objectNow_ = object;
}

Eigen::Isometry3d Executor::grasp() const { return objectNow_ * grasp_; }

std::optional<Executor::Reaction> Executor::onCollision(const Eigen::Isometry3d& palm,
                                                        const std::vector<Eigen::Vector3d>& fingertips, int fingertip)
{
    if (phase_ != Phase::Approaching) return std::nullopt;
    ++collisions_;
    if (static_cast<int>(corrections_.size()) >= p_.max_corrections) {
        phase_ = Phase::Done;
        message_ = fmt::format("collision {} after {} corrections: giving up", collisions_, corrections_.size());
        return std::nullopt;
    }
    // IV-A: the fingertip closest to the object; unknown: the one farthest ahead along the approach.
    if (fingertip < 0 || fingertip >= static_cast<int>(fingertips.size())) {
        double ahead = -1e9;
        for (size_t i = 0; i < fingertips.size(); ++i) {
            const double a = (fingertips[i] - palm.translation()).dot(approach_);
            if (a > ahead) ahead = a, fingertip = static_cast<int>(i);
        }
    }
    const Eigen::Vector3d tip = fingertip >= 0 ? fingertips[size_t(fingertip)] : palm.translation() + 0.1 * approach_;
    Reaction r;
    r.correction.attempt = static_cast<int>(corrections_.size()) + 1;
    r.correction.strategy = p_.strategy;
    r.correction.fingertip = fingertip;
    try {
        r.correction.offset = correctiveOffset(p_.strategy, palm.translation(), approach_, tip, p_.correction, rng_);
    } catch (const std::invalid_argument&) {
        // The fingertip straight ahead of the palm: no side to correct towards; the baseline's move.
        r.correction.offset = correctiveOffset(Strategy::RandomRotation, palm.translation(), approach_, tip, p_.correction, rng_);
    }
    // IV-B: the offset is applied to the grasp pose for good (offsets add up); the pre-grasp keeps
    // its place relative to the grasp pose.
    // The offset is computed in the world; the grasp on the object where it is now.
    const Eigen::Isometry3d relative = grasp_.inverse() * pregrasp_;
    const Eigen::Isometry3d corrected = applyOffset(grasp(), r.correction.offset, 1.0, p_.correction.pivot);
    grasp_ = objectNow_.inverse() * corrected;
    pregrasp_ = grasp_ * relative;
    r.correction.grasp = corrected;
    const std::vector<Eigen::Isometry3d> w = retreat(palm, approach_, r.correction.offset, p_.correction);
    r.retreat = {w[0], w[1], false};
    corrections_.push_back(r.correction);
    phase_ = Phase::Retreating;
    return r;
}

std::optional<Motion> Executor::onMotionEnded(bool reached, bool success, const Eigen::Isometry3d& hand)
{
    if (phase_ == Phase::Retreating) {
        // Approach again along the corrected grasp's own direction.
        const Eigen::Isometry3d target = grasp();
        const Eigen::Vector3d d = target.translation() - hand.translation();
        if (d.norm() > 1e-9) approach_ = d.normalized();
        phase_ = Phase::Approaching;
        return Motion{hand, target, true};
    }
    if (phase_ == Phase::Approaching) {
        phase_ = Phase::Done;
        reached_ = reached;
        success_ = reached && success;
        message_ = success_ ? fmt::format("grasped after {} correction(s)", corrections_.size())
                            : (reached ? "grasp pose reached without the object between thumb and fingers"
                                       : "the approach ended before the grasp pose");
    }
    return std::nullopt;
}

}  // namespace smx::grasp
