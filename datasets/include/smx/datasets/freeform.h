// Free-form objects in clutter, as Mian, Bennamoun and Owens' data set of the ECSAD paper's section 6.2
// (Fig. 7: chef, chicken, parasaurolophus, T. rex, laser-scanned in 50 cluttered scenes): meshes read from
// OFF files (data/meshes/, from CGAL's data set), scaled to table-top size; their models merged from laser
// views around them; scenes of 4-5 of them in random poses touching each other, seen from one view by a
// laser-like or Kinect-like range sensor, with every instance's true pose and occlusion (Mian et al.:
// 1 - visible surface area / total surface area). Issue 29.
#pragma once

#include <smx/datasets/shapes.h>

#include <string>
#include <vector>

namespace smx::datasets {

// An OFF (or COFF) file's vertices and faces (polygons fanned into triangles). Throws std::runtime_error
// naming the file when it cannot be read or is no OFF file.
Mesh readOff(const std::string& file);

struct FreeformModel
{
    std::string name;
    Mesh mesh;                            // scaled, in the model frame (the centroid of its scanned model)
    pcl::PointCloud<pcl::PointXYZ> model; // laser views from around it merged at 1.5 mm (scanAround)
    // Rotations that map the model onto itself within 3 mm (identity first): 180 and 90 deg turns about its
    // principal axes are tried; a pose off by one of them is as right as the truth.
    std::vector<Eigen::Matrix4f> symmetries;
    float size = 0;    // m, the largest extent of its bounding box
    float area = 0;    // m^2, the mesh's surface
};

// The mesh scaled so that its bounding box's largest side is `size` m; its model scanned with rng.
FreeformModel makeFreeformModel(const std::string& name, const Mesh& mesh, float size, std::mt19937& rng);

struct FreeformInstance
{
    size_t model = 0;                                    // index into the models given
    Eigen::Matrix4f truth = Eigen::Matrix4f::Identity(); // model frame -> scene (camera) frame
    float occlusion = 0; // 1 - visible area / total area (self-occlusion included, as Mian et al.)
};

struct FreeformScene
{
    std::vector<FreeformInstance> instances;
    // The view in the camera's frame (the sensor at the origin, z forward, x right, y down), only finite points.
    LabeledCloud view;
};

// `count` distinct models (drawn from all) in uniformly random orientations, each pushed from a random side
// toward the ones placed until it touches them (within 3 mm, not overlapping), seen from 0.75-0.9 m at an
// elevation of 20-50 deg by `sensor` (640 x 480, f = 525 px). Throws std::invalid_argument when count
// exceeds the models or is below 1.
FreeformScene makeFreeformScene(const std::vector<FreeformModel>& models, int count, Sensor sensor, std::mt19937& rng);

// The benchmark's models (smx eval ecsad-pose --freeform): dino 28 cm, camel 24, elephant 22, cow 20, lion 18,
// read from `<dir>/<name>.off` in that order, scanned with one generator seeded `seed`. Throws
// std::runtime_error naming a file that cannot be read.
std::vector<FreeformModel> freeformBenchmarkModels(const std::string& dir, unsigned seed);

// The benchmark's scene i of seed `seed`: 4 + i % 2 objects, drawn from seed * 1000 + 700 + i.
FreeformScene freeformBenchmarkScene(const std::vector<FreeformModel>& models, unsigned seed, int i, Sensor sensor);

} // namespace smx::datasets
