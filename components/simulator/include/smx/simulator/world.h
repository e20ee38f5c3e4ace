// The physics world of the TabletopSimulator on Bullet: the table static, each object one
// dynamic rigid body (a compound for several shapes), a fixed time step, deterministic.
#pragma once

#include <smx/simulator/hand.h>
#include <smx/simulator/scene.h>

#include <map>
#include <memory>
#include <set>

namespace smx::simulator {

// One primitive placed in the world, with the label it renders as (0: table, background).
struct WorldShape
{
    Shape shape; // shape.pose is its pose in the world here
    uint32_t label = 0;
};

struct WorldOptions
{
    double timeStep = 1.0 / 240.0; // s, fixed
    double gravity = 9.81;         // m/s²
    double floorBelowTable = 0.75; // a floor this far below the table top catches what falls off (m)
    // Settled: every object slower than these for `settleHold` seconds (or asleep in Bullet).
    double settleLinear = 0.005; // m/s
    double settleAngular = 0.05; // rad/s
    double settleHold = 0.2;     // s
};

struct SettleResult
{
    bool settled = false;
    double time = 0; // simulated seconds stepped
};

struct PushParams
{
    Eigen::Vector3d contact = Eigen::Vector3d::Zero();    // world frame, m: where the pusher's front touches
    Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // world frame (normalized here)
    double distance = 0.1;                                // m
    double speed = 0.05;                                  // m/s
    double pusherRadius = 0.01;                           // m, a sphere (a fingertip)
    double handPoseEvery = 0.05;                          // s between recorded hand poses
    double settleLimit = 5.0;                             // s of settling after the push
};

// Contact and direction given in another frame (`frame`: that frame's pose in the world, e.g. the
// camera's), as a push in the world frame with the other parameters at their defaults.
inline PushParams pushInWorld(const Eigen::Isometry3d& frame, const Eigen::Vector3d& contact,
                              const Eigen::Vector3d& direction)
{
    PushParams p;
    p.contact = frame * contact;
    p.direction = frame.linear() * direction;
    return p;
}

// Ground-truth contacts: the pairs (first < second) of bodies touching, objects by id, the hand as
// kHandLabel, a pusher as kPusherLabel; the table and the backdrop are background and left out (as the
// SEC scene graphs of section 3.3 exclude the supporting surface).
using ContactPairs = std::vector<std::pair<uint32_t, uint32_t>>;
constexpr uint32_t kPusherLabel = 65533;

struct PushOutcome
{
    double distanceMoved = 0;    // m, by the pusher
    std::vector<Pose> handPoses; // pusher centre, x axis along the push, along the way
    std::vector<ContactPairs> contacts; // with each of handPoses: what touched what (pusher included)
    std::set<uint32_t> touched;  // ids of objects the pusher touched
    SettleResult settle;
};

// A contact of the hand with an object during one step.
struct HandTouch
{
    uint32_t object = 0;
    int part = -1;                                   // HandGeometry::partAt: finger index (0 thumb), -1 palm
    Eigen::Vector3d point = Eigen::Vector3d::Zero(); // world frame, on the hand
    double time = 0;                                 // simulated s (World::time)
};

class World
{
  public:
    explicit World(const Scene& scene, const WorldOptions& options = {});
    ~World();
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    const Scene& scene() const { return scene_; }
    const WorldOptions& options() const { return options_; }

    void step(int steps = 1);
    double time() const { return time_; }
    // Steps until every object is at rest, or `timeLimit` simulated seconds have passed.
    SettleResult settle(double timeLimit = 5.0);
    bool atRest() const;

    // Ground-truth pose of each object's frame (as in the scene file) by id.
    std::map<uint32_t, Pose> poses() const;
    Pose pose(uint32_t id) const;

    // Centre of mass of an object in the world (the body's origin).
    Eigen::Vector3d centreOfMass(uint32_t id) const;

    // Every primitive in world coordinates, for the renderer: table, backdrop (label 0), objects, then
    // hand (kHandLabel) and arm (kArmLabel) when the hand is placed.
    std::vector<WorldShape> shapes() const;

    // The hand (hand.h): one kinematic body of palm, fingers, fingertips and marker; the arm is rendered
    // only. Not in the world until placed. placeHand sets where it is at the end of the next step (Bullet
    // takes its velocity from the change, so what it sweeps through is pushed).
    void setHandGeometry(const HandGeometry& geometry, const Eigen::Vector3d& shoulder);
    const HandGeometry& handGeometry() const;
    void placeHand(const Pose& palm);
    void removeHand();
    bool hasHand() const;
    Pose handPose() const; // identity when there is no hand
    // The hand's contacts with objects (penetration or ≤ 1 mm apart) in the steps since the last call.
    std::vector<HandTouch> takeHandTouches();
    // The bodies in contact now (Bullet's contact points at most `tolerance` m apart, as of the last step).
    ContactPairs contacts(double tolerance = 0.001) const;

    // An object moved by hand, as in the sensitivity test: kinematic (no gravity, not pushed) until
    // set dynamic again, then at rest where it is.
    void setKinematic(uint32_t id, bool kinematic);
    void setObjectPose(uint32_t id, const Pose& pose); // the object's frame, as in the scene file

    // Moves a kinematic sphere from `contact − direction·radius` along `direction` for `distance`
    // at `speed` with physics stepping, removes it, then settles.
    PushOutcome push(const PushParams& params);

  private:
    void recordHandTouches();
    ContactPairs contactsWith(const void* extra, uint32_t extraId, double tolerance) const;
    struct Impl;
    Scene scene_;
    WorldOptions options_;
    std::unique_ptr<Impl> impl_;
    double time_ = 0;
};

} // namespace smx::simulator
