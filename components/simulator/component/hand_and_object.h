// The TabletopSimulator's hand and localized object as the robot knows them, per image frame: the hand
// in the World frame and in the head camera's (true, and as the forward kinematics gives it, with an
// error drawn per grasp command), the localized object in both frames.
#pragma once

#include "head_camera.h"
#include "simulator_part.h"

#include <smx/msg/types.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace smx::simulator {

class HandAndObject
{
  public:
    struct Settings
    {
        std::vector<double> armShoulder{0.45, -0.55, 0.35}; // m, world frame
        uint32_t localizedObject = 1;                       // 0: none
        double fkErrorPosition = 0.02;                      // m, σ per axis
        double fkErrorRotationDeg = 3.0;                    // σ per axis
    };
    static const ParamBindings<Settings>& bindings();
    static void describe(ManifestBuilder& m); // its ports: hand_camera, hand_fk, object, object_camera

    // `seed`: of the forward kinematics error. std::invalid_argument for a localized object not in the
    // World's scene.
    HandAndObject(PartHost& host, World& world, const Settings& s, uint64_t seed, const HeadCamera& camera);

    // A new systematic forward kinematics error (per grasp command): Gaussian per axis.
    void drawFkError();
    // The hand (when there is one) on `hand`, `hand_camera` and `hand_fk`, the localized object on
    // `object` and `object_camera`, all stamped `stamp`, in the head camera's frame of its last image.
    void publish(int64_t stamp);

  private:
    msg::HandPose handIn(const Eigen::Isometry3d& frame, const std::string& frameId,
                         const Eigen::Isometry3d& error = Eigen::Isometry3d::Identity()) const;
    void publishHand(int64_t stamp);
    void publishObject(int64_t stamp);

    const World& world_;
    Settings s_;
    const HeadCamera& camera_;
    Output<msg::HandPose> handOut_, handCameraOut_, handFkOut_;
    Output<msg::ObjectPose> objectOut_, objectCameraOut_;
    Bounds localizedBounds_;
    std::mt19937_64 fkRng_;
    Eigen::Isometry3d fkError_ = Eigen::Isometry3d::Identity(); // palm_fk = palm · fkError: about the palm, hand frame
};

} // namespace smx::simulator
