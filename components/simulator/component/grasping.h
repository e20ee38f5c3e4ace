// The TabletopSimulator's grasping: GraspCommands (the hand along straight lines) and
// ObjectMotionCommands run in the World frame by frame at `image_rate_hz` simulated: physics for a
// frame period, then the head camera's image with the hand and the localized object; one GraspOutcome
// per command; once the World is at rest again, a new cloud.
#pragma once

#include "hand_and_object.h"
#include "head_camera.h"
#include "simulator_part.h"

#include <smx/msg/types.h>
#include <smx/simulator/grasp.h>
#include <smx/simulator/world.h>

#include <cstdint>

namespace smx::simulator {

class Grasping
{
  public:
    struct Settings
    {
        double imageRateHz = 15;   // images per simulated second while something moves
        double realTimeFactor = 1; // simulated seconds per wall-clock second (at most)
    };
    static const ParamBindings<Settings>& bindings();
    static void describe(ManifestBuilder& m); // its ports: grasp, object_motion, grasp_outcome

    // `settleLimit`: simulated s to wait for the World to come to rest after a motion (the table top's).
    Grasping(PartHost& host, World& world, const Settings& s, double settleLimit, HeadCamera& camera,
             HandAndObject& hand);

    // One image frame: the head camera's image, the hand and the localized object, all stamped `stamp`
    // (0: when the image is rendered); returns the image's render time, ms.
    double imageFrame(int64_t stamp = 0);

  private:
    void onFrame();
    // Poses in header.frame_id: "world", "table" or empty: world frame; "camera": the head camera's
    // current frame (that of hand_camera and image).
    void onGrasp(const msg::GraspCommand& c);
    void onObjectMotion(const msg::ObjectMotionCommand& c);
    void publishOutcome(const GraspReport& r, int64_t stamp = 0);
    void started(); // a grasp or an object motion

    PartHost& host_;
    World& world_;
    double settleLimit_;
    HeadCamera& camera_;
    HandAndObject& hand_;
    Output<msg::GraspOutcome> outcomeOut_;
    GraspRunner runner_;
    double framePeriod_; // simulated s per image
    bool busy_ = false;  // a grasp or motion runs, or the world settles after one
    int restFrames_ = 0;
    double idleSince_ = 0; // simulated s when nothing was moved any more
    int64_t frames_ = 0, grasps_ = 0;
    double physicsMs_ = 0, imageMs_ = 0;               // summed over the frames of the current motion
    static constexpr double maxGraspSpeed_ = 1.0;      // m/s
    static constexpr double maxMotionDuration_ = 60.0; // s
};

} // namespace smx::simulator
