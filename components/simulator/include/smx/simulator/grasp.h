// Grasp execution and scripted object motions in the TabletopSimulator's world (plain data, no DDS):
// the hand moves along straight lines at a set speed with physics stepping, so a fingertip that touches
// an object pushes it; an object can be moved kinematically by a displacement over a duration (the
// sensitivity test of Schiebener, Vahrenkamp, Asfour, section V, and a distractor).
#pragma once

#include <smx/simulator/world.h>

#include <optional>
#include <string>
#include <vector>

namespace smx::simulator {

struct GraspRequest
{
    Pose pregrasp, grasp; // palm poses (hand frame, hand.h), world frame
    double speed = 0.05;  // m/s; ≤ 0: stop the hand where it is
    uint64_t seq = 0;     // the command's header.seq, echoed in the report
};

struct GraspReport
{
    uint64_t seq = 0;
    bool reached = false;                // the hand arrived at the grasp pose
    bool success = false;                // reached, with an object's centre of mass between thumb and fingers
    bool interrupted = false;            // stopped (speed 0) or replaced by a new request before the grasp pose
    std::vector<uint32_t> held;          // objects between thumb and fingers at the grasp pose
    std::vector<HandTouch> firstTouches; // the first touch of each (object, part) on the way
    double duration = 0;                 // simulated s from the request to the end
    std::string message;
};

struct ObjectMotion
{
    uint32_t object = 0;
    Eigen::Vector3d displacement = Eigen::Vector3d::Zero(); // world frame, m
    double duration = 0.5;                                  // s; ≤ one step: moved in one step
};

class GraspRunner
{
  public:
    // Rotation is interpolated along with the position, at `speed / rotationRadius` rad/s at most.
    explicit GraspRunner(World& world, double rotationRadius = 0.1);

    // Starts a grasp: the hand moves in a straight line from where it is to the pre-grasp pose, then to
    // the grasp pose (without a hand yet, it appears at the pre-grasp pose). A request while another runs
    // replaces it: the replaced one's report is returned (interrupted). speed ≤ 0 stops the hand where it
    // is: its own report is returned too (interrupted, not reached). Every request gets one report.
    std::vector<GraspReport> start(const GraspRequest& request);
    // Starts moving an object (replacing a motion of the same object). Throws std::out_of_range for an
    // unknown id.
    void moveObject(const ObjectMotion& motion);

    bool graspActive() const { return grasp_.has_value(); }
    bool motionActive() const { return !motions_.empty(); }
    bool active() const { return graspActive() || motionActive(); }

    // Steps the world for `seconds` (whole physics steps), the hand along its path and the moved objects
    // each step; returns the grasps that ended.
    std::vector<GraspReport> advance(double seconds);

    // Runs until nothing is active, then until the world is at rest; at most `limit` simulated s.
    std::vector<GraspReport> runToEnd(double limit = 30);

  private:
    struct Segment
    {
        Eigen::Isometry3d from, to;
        double duration;
    };
    struct Running
    {
        GraspRequest request;
        std::vector<Segment> path;
        size_t segment = 0;
        double t = 0; // in the segment
        double started = 0;
        std::vector<HandTouch> firstTouches;
    };
    struct Moving
    {
        ObjectMotion motion;
        Pose start;
        double t = 0;
    };
    void stepOnce(std::vector<GraspReport>& done);
    GraspReport finish(Running& r, bool reached);
    double segmentDuration(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double speed) const;

    World& world_;
    double rotationRadius_;
    std::optional<Running> grasp_;
    std::vector<Moving> motions_;
};

} // namespace smx::simulator
