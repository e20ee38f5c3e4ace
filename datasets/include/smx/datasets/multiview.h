// The multi-view dataset, simulated (Mustafa et al., section IV-A, with the simulator's renderer; a data set
// beside the simulator, not in smx_multiview): a work
// cell watched by three Kinect-like cameras in a near-equilateral triangle with known extrinsics, a
// 24-patch colour checker in front of each, three lighting conditions, and a catalogue of 40 objects
// chosen as the paper chose its own: pairs of the same shape in different colours and of the same colour
// in slightly different shapes; boxes, cylinders, spheres, compounds and hollow objects.
#pragma once

#include <smx/multiview/checker.h>
#include <smx/multiview/color.h>
#include <smx/multiview/recognizer.h>
#include <smx/multiview/textlets.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace smx::datasets {

// Section IV-A: "'standard', 'dark' and 'bright'".
enum class Lighting { Standard, Dark, Bright };
const char* lightingName(Lighting l);
constexpr std::array<Lighting, 3> kLightings = {Lighting::Standard, Lighting::Dark, Lighting::Bright};

struct CatalogueObject
{
    int id = 0;        // 0..39
    std::string name;  // e.g. "box 10x6x4 red"
    std::string group; // what it is paired with ("box 10x6x4": same shape, other colours)
    std::vector<simulator::Shape> shapes; // in the object's frame, resting on z = 0 upright
    bool can_lie = false; // boxes and cylinders also rest on their sides
};

// The 40 objects, the same every time.
const std::vector<CatalogueObject>& catalogue();

// The centre of the object's bounding box, object frame: where its symmetries (a box's, a cylinder's) keep it.
Eigen::Vector3d objectCentre(const CatalogueObject& object);

struct Rig
{
    std::array<simulator::Camera, 3> cameras; // poses in the world (the table top at z = 0)
    // Each camera's own colour response (the paper: "different sensors"), a 3x3 map of rendered RGB.
    std::array<Eigen::Matrix3f, 3> response;
};

// Three cameras 0.75 m from the workspace centre, 0.55 m above the table, 120 deg apart (+ a few degrees:
// "close to equilateral"), looking at the centre; a 320 x 240 window of a 525 px Kinect image around it.
Rig makeRig();

// Where camera `camera`'s checker lies: 0.19 m from the workspace centre toward the camera, 0.12 m to
// the side, facing it (its patches of 2.2 cm, 2.5 cm apart).
multiview::CheckerPlacement checkerPlacement(const Rig& rig, int camera);

struct View
{
    std::vector<multiview::ColoredPoint> points; // the whole view (table, checker, object), camera frame, lit colours
    Eigen::Isometry3f camera_pose = Eigen::Isometry3f::Identity(); // camera -> world
    multiview::CheckerPatches checker{};         // the checker's patches as this camera sees them (mean colour)
    bool checker_seen = false;        // every patch with enough pixels
    size_t object_pixels = 0;         // ground truth, for the dataset's statistics
    // With SampleOptions::organized: the camera's whole image as an organized cloud (row-major, NaN where
    // nothing was seen), colours as lit -- what a camera component publishes.
    uint32_t width = 0, height = 0;
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
};

struct Sample
{
    int object = 0;
    Lighting lighting = Lighting::Standard;
    int index = 0;                                   // the pose's number under this lighting
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity(); // object -> world
    std::array<View, 3> views;
};

struct SampleOptions
{
    bool checker = true; // false: no checker in the scene (its absence is then reported)
    uint64_t seed = 1;
    bool organized = false; // also fill View::width, height, xyz, rgb
    bool object = true;     // false: the bare table (and checkers)
};

// Sample `index` of `object` under `lighting`: a random pose on the table (turned about z, boxes and
// cylinders on a random side), the lighting's level and colour cast with a per-sample variation, every
// camera's response; the same for the same arguments.
Sample renderSample(const CatalogueObject& object, Lighting lighting, int index, const Rig& rig,
                    const SampleOptions& options = {});

// What the recognizer gets of a view (its points, its camera's pose, its checker when seen).
multiview::ViewInput viewInput(const View& view);
std::vector<multiview::ViewInput> viewInputs(const Sample& sample);

} // namespace smx::datasets
