// Scene model of the TabletopSimulator: a table (a static box) and rigid objects made of boxes,
// cylinders and spheres, loaded from config/scenes/*.yaml or generated from a seed.
// World frame: z up, metres; the table top is at z = 0 by default.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::simulator {

using Color = std::array<uint8_t, 3>;

struct Pose
{
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

    Eigen::Isometry3d isometry() const;
    static Pose fromIsometry(const Eigen::Isometry3d& T);
};

enum class ShapeType { Box, Cylinder, Sphere };
const char* toString(ShapeType t);

// A simple texture fixed to the shape (it moves with it): squares or stripes of the shape's colour
// and a second one, `period` metres each, in the shape's local frame.
struct Texture
{
    enum class Type { None, Checker, Stripes };
    Type type = Type::None;
    Color color{255, 255, 255}; // the second colour
    double period = 0.02;       // m; checker squares or stripe width
    // Which of the two colours a local point has: false = the shape's own colour.
    bool second(const Eigen::Vector3d& local) const;
};

struct Shape
{
    ShapeType type = ShapeType::Box;
    Eigen::Vector3d size = Eigen::Vector3d(0.1, 0.1, 0.1); // box: full extents x, y, z (m)
    double radius = 0.05;                                  // cylinder, sphere (m)
    double height = 0.1;                                   // cylinder, along its local z (m)
    Pose pose;                                             // in the object's frame
    Color color{200, 200, 200};
    Texture texture;

    double volume() const;
    Eigen::Vector3d halfExtents() const; // of the shape's local bounding box
};

struct Object
{
    uint32_t id = 1; // label in the ground truth; 0 is reserved for table and background
    std::string name;
    Pose pose; // of the object's frame in the world
    std::vector<Shape> shapes;
    double mass = 0.2;     // kg
    double friction = 0.5; // Bullet friction coefficient
};

struct Table
{
    Eigen::Vector3d size = Eigen::Vector3d(1.2, 0.8, 0.04); // m
    Pose pose;                                              // centre of the box; default puts the top at z = 0
    Color color{150, 110, 70};
    Texture texture;
    double friction = 0.5;
    Table() { pose.position = Eigen::Vector3d(0, 0, -0.02); }
    double topZ() const { return pose.position.z() + 0.5 * size.z(); }
};

// A grasp to try on an object (grasp scenes): the palm pose (hand frame H, hand.h) at the grasp, in
// the object's frame as the scene places it; the pre-grasp pose is `pregraspDistance` back along −x
// of H. `expectSuccess`: the scene's author's claim, checked by tests/simulator/test_grasp.cpp.
struct GraspSpec
{
    std::string name;
    uint32_t object = 1;
    Pose grasp;                    // in the object's frame
    double pregraspDistance = 0.1; // m
    double speed = 0.05;           // m/s
    bool expectSuccess = true;     // false: a finger touches the object before the grasp pose
};

struct Scene
{
    std::string name;
    Table table;
    std::vector<Object> objects;
    // Static boxes rendered as background (label 0), e.g. a textured wall behind the table; they also
    // collide. World frame.
    std::vector<Shape> backdrop;
    std::vector<GraspSpec> grasps;
};

// The palm poses of a grasp in the world, for the object's pose in the scene file.
struct GraspPoses
{
    Pose pregrasp, grasp;
};
GraspPoses graspPoses(const Scene& scene, const GraspSpec& g);

// An object's bounding box in its own frame: the union of its shapes' local bounding boxes.
struct Bounds
{
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    Eigen::Vector3d extent = Eigen::Vector3d::Zero(); // full sizes x, y, z
};
Bounds objectBounds(const Object& o);
// The same for the scene's object with this id; throws std::out_of_range when there is none.
Bounds objectBounds(const Scene& scene, uint32_t id);

// A bad scene file: the message names the file, the line and the key.
class SceneError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

// Loads a scene file (format: components/simulator/README.md). Throws SceneError.
Scene loadScene(const std::string& path);
// Parses scene YAML text; `source` names it in error messages.
Scene parseScene(const std::string& yaml, const std::string& source = "<string>");

struct RandomSceneOptions
{
    int minObjects = 3;
    int maxObjects = 8;
    double areaX = 0.5; // objects placed within ±areaX/2, ±areaY/2 around the table centre (m)
    double areaY = 0.4;
};
// A random scene, the same for the same seed: boxes, cylinders, spheres and L/step/T compounds
// placed without overlap just above the table.
Scene randomScene(uint64_t seed, const RandomSceneOptions& options = {});

} // namespace smx::simulator
