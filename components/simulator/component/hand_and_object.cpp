#include "hand_and_object.h"

#include <smx/perception/eigen.h>
#include <smx/simulator/hand.h>

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace smx::simulator {

const ParamBindings<HandAndObject::Settings>& HandAndObject::bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("arm_shoulder", &Settings::armShoulder)
            .unit("m")
            .description("where the rendered upper arm ends, world frame (out of view)");
        b.bind("localized_object", &Settings::localizedObject)
            .range(0, 65533)
            .description("the object whose pose object and object_camera report (0: none)");
        b.bind("fk_error_position", &Settings::fkErrorPosition)
            .unit("m")
            .range(0, 0.5)
            .description("hand_fk: standard deviation of the forward kinematics' position error, per axis");
        b.bind("fk_error_rotation_deg", &Settings::fkErrorRotationDeg)
            .unit("deg")
            .range(0, 90)
            .description("hand_fk: standard deviation of its rotation error, per axis");
    });
}

void HandAndObject::describe(ManifestBuilder& m)
{
    m.output<msg::HandPose>("hand_camera")
        .description("hand (palm pose, fingertips) in the current head camera frame, per image frame");
    m.output<msg::HandPose>("hand_fk").description(
        "the hand as the robot's forward kinematics gives it, in the head camera frame: the true pose with a "
        "systematic error drawn per grasp command (the HandTracker's initial guess, III-A)");
    m.output<msg::ObjectPose>("object").description(
        "the localized object (world frame), per image frame: the visual servoing's object localization "
        "(Fig. 3), from the ground truth");
    m.output<msg::ObjectPose>("object_camera").description("the same object in the head camera frame");
}

HandAndObject::HandAndObject(PartHost& host, World& world, const Settings& s, uint64_t seed, const HeadCamera& camera)
    : world_(world), s_(s), camera_(camera), handOut_(host.output<msg::HandPose>("hand")),
      handCameraOut_(host.output<msg::HandPose>("hand_camera")), handFkOut_(host.output<msg::HandPose>("hand_fk")),
      objectOut_(host.output<msg::ObjectPose>("object")),
      objectCameraOut_(host.output<msg::ObjectPose>("object_camera")), fkRng_(seed + 1)
{
    if (s_.localizedObject != 0) {
        try {
            localizedBounds_ = objectBounds(world.scene(), s_.localizedObject);
        } catch (const std::out_of_range&) {
            throw std::invalid_argument(fmt::format("property localized_object: scene '{}' has no object {}",
                                                    world.scene().name, s_.localizedObject));
        }
    }
    drawFkError();
    world.setHandGeometry(HandGeometry{}, point(s_.armShoulder, "arm_shoulder"));
}

void HandAndObject::drawFkError()
{
    fkError_ = forwardKinematicsError(fkRng_, s_.fkErrorPosition, s_.fkErrorRotationDeg * M_PI / 180.0);
}

void HandAndObject::publish(int64_t stamp)
{
    if (world_.hasHand()) publishHand(stamp);
    publishObject(stamp);
}

// The hand in a frame whose pose in the world is `frame`: palm pose and fingertips.
// `error` (hand frame) is applied to the palm pose first: forward kinematics with its error.
msg::HandPose HandAndObject::handIn(const Eigen::Isometry3d& frame, const std::string& frameId,
                                    const Eigen::Isometry3d& error) const
{
    msg::HandPose h;
    h.header().frame_id(frameId);
    const Eigen::Isometry3d palm = frame.inverse() * world_.handPose().isometry() * error;
    h.palm(perception::toMsg(palm));
    for (const Eigen::Vector3d& t : world_.handGeometry().fingertips(palm))
        h.fingertips().push_back(perception::toMsg(t));
    return h;
}

void HandAndObject::publishHand(int64_t stamp)
{
    msg::HandPose world = handIn(Eigen::Isometry3d::Identity(), "world");
    msg::HandPose camera = handIn(camera_.imagePose(), "camera");
    msg::HandPose fk = handIn(camera_.imagePose(), "camera", fkError_);
    for (msg::HandPose* h : {&world, &camera, &fk})
        h->header().stamp_ns(stamp);
    handOut_.publish(world);
    handCameraOut_.publish(camera);
    handFkOut_.publish(fk);
}

void HandAndObject::publishObject(int64_t stamp)
{
    if (s_.localizedObject == 0) return;
    auto fill = [&](const Eigen::Isometry3d& frame, const std::string& id, msg::ObjectPose& o) {
        o.header().frame_id(id);
        o.header().stamp_ns(stamp);
        o.object_id(s_.localizedObject);
        const Eigen::Isometry3d T = frame.inverse() * world_.pose(s_.localizedObject).isometry();
        o.placement(perception::toMsg(T));
        o.centre(perception::toMsg(Eigen::Vector3d(T * localizedBounds_.centre)));
        o.extent(perception::toMsg(localizedBounds_.extent));
    };
    msg::ObjectPose world, camera;
    fill(Eigen::Isometry3d::Identity(), "world", world);
    fill(camera_.imagePose(), "camera", camera);
    objectOut_.publish(world);
    objectCameraOut_.publish(camera);
}

} // namespace smx::simulator
