// The GraspExecutor's decisions on plain data (section IV-B): approach the grasp pose; on a detected
// collision retreat (2 cm straight, 2 cm more with half of the offset), correct the grasp pose by
// the strategy's offset and approach again, up to a set number of corrections. The component
// (grasp_plugin.cpp) only turns messages into these calls and the returned motions into commands.
#pragma once

#include <smx/grasp/correction.h>

#include <optional>
#include <string>
#include <vector>

namespace smx::grasp {

// A straight-line motion for the hand: to `via`, then to `to` (the simulator's GraspCommand).
struct Motion
{
    Eigen::Isometry3d via, to;
    bool approach = false; // true: towards the grasp pose; false: a retreat
};

struct Correction
{
    int attempt = 0; // 1 for the first
    Strategy strategy = Strategy::Rotation;
    int fingertip = -1;
    Offset offset;
    Eigen::Isometry3d grasp; // the corrected grasp pose
};

struct ExecutorParams
{
    Strategy strategy = Strategy::Rotation;
    int max_corrections = 4; // section V, Fig. 5: up to four corrections
    CorrectionParams correction;
    uint32_t seed = 1; // the random strategy's
};

class Executor
{
  public:
    explicit Executor(const ExecutorParams& p = {});

    // A new grasp: returns the approach. Replaces a grasp under way. With the object's pose (world) the
    // grasp is kept relative to the object, as the paper's visual servoing approaches "the intended
    // grasping pose relative to the object" (Fig. 3): each approach after a correction goes to the
    // corrected grasp on the object where it is seen now (onObject), also after the collision pushed it.
    Motion start(const Eigen::Isometry3d& pregrasp, const Eigen::Isometry3d& grasp,
                 const std::optional<Eigen::Isometry3d>& object = std::nullopt);
    // The object's latest pose (world); ignored for a grasp started without one. An approach under way
    // keeps its target: re-aiming it while a finger pushes the object chases the object (tried in the
    // simulator: objects pushed 10-20 cm); the next approach after a correction takes the new pose.
    void onObject(const Eigen::Isometry3d& object);

    struct Reaction
    {
        Correction correction;
        Motion retreat;
    };
    // A collision while approaching, with the hand's palm pose and fingertips (world) at that moment
    // and the index of the fingertip closest to the moving object (-1: unknown, then the fingertip
    // farthest ahead is taken). Nothing while retreating or idle, or when no correction is left
    // (then finished() with failure).
    std::optional<Reaction> onCollision(const Eigen::Isometry3d& palm, const std::vector<Eigen::Vector3d>& fingertips,
                                        int fingertip);

    // The motion under way ended (`reached`: at its end pose, `success`: the simulator's grasp test).
    // After a retreat: the next approach, from where the hand is to the corrected grasp pose.
    std::optional<Motion> onMotionEnded(bool reached, bool success, const Eigen::Isometry3d& hand);

    enum class Phase { Idle, Approaching, Retreating, Done };
    Phase phase() const { return phase_; }
    bool succeeded() const { return success_; }
    bool reached() const { return reached_; } // the last approach arrived at the grasp pose
    int collisions() const { return collisions_; }
    int corrections() const { return static_cast<int>(corrections_.size()); }
    const std::string& message() const { return message_; }
    // The grasp pose (world) as it stands: on the object where it is now, with the corrections so far.
    Eigen::Isometry3d grasp() const;

  private:
    ExecutorParams p_;
    std::mt19937 rng_;
    Phase phase_ = Phase::Idle;
    Eigen::Isometry3d pregrasp_ = Eigen::Isometry3d::Identity(), grasp_ = Eigen::Isometry3d::Identity();
    Eigen::Vector3d approach_ = Eigen::Vector3d::UnitX();
    std::optional<Eigen::Isometry3d> object_;                       // with one: grasp_ is in its frame
    Eigen::Isometry3d objectNow_ = Eigen::Isometry3d::Identity(); // its latest pose
    std::vector<Correction> corrections_;
    int collisions_ = 0;
    bool success_ = false;
    bool reached_ = false;
    std::string message_;
};

}  // namespace smx::grasp
