// TabletopSimulator: a Bullet world of objects on a table, rendered as an organized RGB-D cloud
// with ground-truth labels; pushes from PushCommand move a kinematic pusher through it; grasps from
// GraspCommand move the hand (hand.h) through it while a head camera with ego-motion films it.
// The plugin only adapts smx_simulator (no DDS there) to ports and properties, in parts that share
// the one World the component owns, each with its settings, properties, ports and handlers:
//   TableTop             the scene and pushes (table_top.h)
//   HeadCamera           the clouds, their ground truth and the images (head_camera.h)
//   HandAndObject        the hand and the localized object per image frame (hand_and_object.h)
//   Grasping             grasps and object motions, frame by frame (grasping.h)
//   SceneGraphPublisher  a push's ground-truth scene graphs (scene_graph_publisher.h)
#include "grasping.h"
#include "hand_and_object.h"
#include "head_camera.h"
#include "scene_graph_publisher.h"
#include "simulator_part.h"
#include "table_top.h"

#include <smx/simulator/world.h>

#include <memory>
#include <optional>

namespace smx::simulator {

class TabletopSimulatorComponent : public PartHost
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Rigid-body table top on Bullet: renders an organized RGB-D cloud with Kinect-like noise and "
                      "ground-truth labels, and executes pushes with a kinematic pusher");
        HeadCamera::describe(m);
        TableTop::describe(m);
        SceneGraphPublisher::describe(m);
        HandAndObject::describe(m);
        Grasping::describe(m);
        TableTop::bindings().declare(m);
        HeadCamera::bindings().declare(m);
        HandAndObject::bindings().declare(m);
        Grasping::bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(TableTop::bindings(), s_.table);
        applyProperties(HeadCamera::bindings(), s_.camera);
        applyProperties(HandAndObject::bindings(), s_.hand);
        applyProperties(Grasping::bindings(), s_.grasping);
        world_ = std::make_unique<World>(TableTop::makeScene(s_.table));
        const SettleResult settled = world_->settle(s_.table.push.settleLimit);
        camera_.emplace(*this, *world_, s_.camera, s_.table.seed);
        graphs_.emplace(*this, *world_);
        table_.emplace(*this, *world_, s_.table, *camera_, *graphs_);
        hand_.emplace(*this, *world_, s_.hand, s_.table.seed, *camera_);
        grasping_.emplace(*this, *world_, s_.grasping, s_.table.push.settleLimit, *camera_, *hand_);
        const Scene& scene = world_->scene();
        log().info("scene '{}': {} objects, settled {} after {:.2f} s simulated", scene.name, scene.objects.size(),
                   settled.settled ? "yes" : "no", settled.time);
        setMetric("scene", scene.name);
    }

    void onConnect() override
    {
        if (!camera_->hasCloud()) camera_->renderCloud();
        if (!camera_->hasImage()) grasping_->imageFrame();
    }

  private:
    // As the properties set them.
    struct Settings
    {
        TableTop::Settings table;
        HeadCamera::Settings camera;
        HandAndObject::Settings hand;
        Grasping::Settings grasping;
    } s_;
    std::unique_ptr<World> world_; // the one the parts share
    std::optional<HeadCamera> camera_;
    std::optional<SceneGraphPublisher> graphs_;
    std::optional<TableTop> table_;
    std::optional<HandAndObject> hand_;
    std::optional<Grasping> grasping_;
};

} // namespace smx::simulator

SMX_REGISTER_COMPONENT(smx::simulator::TabletopSimulatorComponent, "TabletopSimulator")
