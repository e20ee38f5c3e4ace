// The TabletopSimulator's table top: the scene the World is made of (a scene file or a seeded random
// scene) and pushes: a PushCommand moves the pusher through the World (its poses on `hand`), then the
// push's scene graphs, a new cloud once the World is at rest, and the PushResult.
#pragma once

#include "head_camera.h"
#include "scene_graph_publisher.h"
#include "simulator_part.h"

#include <smx/msg/types.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <cstdint>
#include <string>

namespace smx::simulator {

class TableTop
{
  public:
    // The scene and the push parameters of smx_simulator (their defaults in world.h). The other parts
    // share `seed` and `push.settleLimit`.
    struct Settings
    {
        std::string scene = "config/scenes/two_boxes.yaml"; // or "random"
        uint64_t seed = 0;                                  // of the noise, a random scene and the FK error
        int randomObjects = 6;                              // objects in a random scene
        PushParams push;                                    // the pusher's radius and the settle time limit
    };
    static const ParamBindings<Settings>& bindings();
    static void describe(ManifestBuilder& m); // its ports: push, hand, push_result

    // The scene file's scene (SceneError names file, line and key), or the seeded random one.
    static Scene makeScene(const Settings& s);

    TableTop(PartHost& host, World& world, const Settings& s, HeadCamera& camera, SceneGraphPublisher& graphs);

  private:
    // Contact point and direction are in header.frame_id: "world" (or "table"), else the camera frame.
    void onPush(const msg::PushCommand& c);
    void publishHandPoses(const PushOutcome& o);

    PartHost& host_;
    World& world_;
    Settings s_;
    HeadCamera& camera_;
    SceneGraphPublisher& graphs_;
    Output<msg::HandPose> handOut_;
    Output<msg::PushResult> resultOut_;
    int64_t pushes_ = 0;
    static constexpr double maxPushDistance_ = 1.0;  // m
    static constexpr double maxPushDuration_ = 60.0; // s
    int64_t lastPushStamp_ = 0;      // the last push executed: its stamp and source (a resend of it is ignored)
    std::string lastPushSource_;
};

} // namespace smx::simulator
