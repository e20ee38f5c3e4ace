// The TabletopSimulator's ground truth for Semantic Event Chains (SEC section 3.3): each push as one
// recording of scene graphs on `scene_graph`, from the World's objects and contacts.
#pragma once

#include "simulator_part.h"

#include <smx/msg/types.h>
#include <smx/simulator/world.h>

#include <cstdint>

namespace smx::simulator {

class SceneGraphPublisher
{
  public:
    static void describe(ManifestBuilder& m); // its port: scene_graph

    SceneGraphPublisher(PartHost& host, const World& world);

    // The push `o` as recording `recording`: every object present throughout, the pusher while it moves;
    // at rest before (frame 0, `before`), one graph per hand pose, at rest after (last, the World's now).
    void publish(uint64_t recording, const ContactPairs& before, const PushOutcome& o);

  private:
    const World& world_;
    Output<msg::SceneGraph> out_;
};

} // namespace smx::simulator
