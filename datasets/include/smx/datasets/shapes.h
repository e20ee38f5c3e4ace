// Training and test data for the ECSAD edge detectors (section 4, Fig. 3) and pose estimation (section 6.2;
// a data set beside the simulator, not in smx_ecsad): CAD-like shapes as triangle meshes
// (boxes, L and T blocks, chamfered blocks, cylinders, cones, and table tops with objects on them),
// point clouds sampled from them -- the whole surface ("an ideal CAD model, resampled to a point
// cloud"), or one view with stereo-like or Kinect-like noise -- and labels from the geometry: points
// near an edge whose faces bend by more than a sharp angle are edges, a transition zone beyond is
// ignored ("transition regions between edges and non-edges are discarded during training"), the rest
// are non-edges.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace smx::datasets {

struct Mesh
{
    std::vector<Eigen::Vector3f> vertices;
    std::vector<Eigen::Vector3i> triangles; // counter-clockwise seen from outside
    // Appends another mesh (its vertices moved by pose).
    void append(const Mesh& other, const Eigen::Isometry3f& pose = Eigen::Isometry3f::Identity());
};

// Assembly: a free-form-like object without symmetry (a block with a cylinder standing off centre on it
// and a cone against one side), as Mian et al.'s objects; not among allShapes() (the edge training set).
enum class ShapeKind { Box, LBlock, TBlock, ChamferedBlock, Cylinder, Cone, Assembly };
const char* shapeName(ShapeKind kind);
std::vector<ShapeKind> allShapes();

// A shape standing on z = 0, about `size` m across, proportions drawn from rng (within fixed ranges).
// Cylinders and cones have 48 sides: neighbouring side faces bend by 7.5 deg, far below a sharp angle.
Mesh makeShape(ShapeKind kind, float size, std::mt19937& rng);
// A box of x * y * z m standing on z = 0, centred on the z axis.
Mesh makeBox(float x, float y, float z);
// A table slab, its top at z = 0, centred on the origin.
Mesh makeTable(float width = 0.6f, float depth = 0.4f, float thickness = 0.03f);
// A table top (a 60 x 40 cm slab, 3 cm thick) with 2-4 random shapes standing on it, not overlapping.
Mesh makeTableScene(std::mt19937& rng);

// Labels of section 4's training data.
enum Label : int { NonEdge = 0, Edge = 1, Ignored = 2 };

struct LabelParams
{
    float sharp_angle_deg = 30; // faces bending by more than this meet in an edge
    float edge_width = 0.004f;  // m from the edge: Edge (the 4 mm resolution)
    float ignore_width = 0.008f; // m from the edge: up to here Ignored, beyond NonEdge
};

// The mesh's sharp edges as segments (pairs of points).
std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> sharpEdges(const Mesh& mesh, float sharp_angle_deg);

struct LabeledCloud
{
    pcl::PointCloud<pcl::PointXYZ> points; // what the sensor gives (noisy for views)
    std::vector<Eigen::Vector3f> truth;    // the surface point each came from
    std::vector<int> labels;               // Label, from truth
};

// Labels from the true positions: distance to the nearest sharp edge.
void labelEdges(const Mesh& mesh, LabeledCloud& cloud, const LabelParams& params = {});

// "An ideal CAD model, resampled to a point cloud": uniform random points on the whole surface, about one
// per spacing^2, no noise.
LabeledCloud sampleSurface(const Mesh& mesh, float spacing, std::mt19937& rng, const LabelParams& labels = {});

// Laser: a laser scanner like the Minolta of Mian et al.'s dataset (the paper's section 6.2), 0.2 mm axial.
enum class Sensor { Stereo, Kinect, Laser };
const char* sensorName(Sensor s);

struct ViewParams
{
    // A 640 x 480 pinhole camera (fx = fy = 525 px) at `camera` looking at `target`, z up.
    Eigen::Vector3f camera{0.0f, -0.55f, 0.45f};
    Eigen::Vector3f target{0.0f, 0.0f, 0.04f};
    int width = 640;
    int height = 480;
    float focal = 525;
};

// One view by ray casting, then the sensor's noise on depth (laser: 0.2 mm, nothing else):
// - Kinect-like: axial noise sigma(z) = 1.2 mm + 1.9 mm (z - 0.4 m)^2 (Nguyen, Izadi, Lovell 2012) and
//   the disparity quantization of a 7.5 cm baseline at 1/8 px (step z^2 / (f b) / 8);
// - stereo-like: the block matching window's smoothing (the depth averaged over 5 x 5 px of the same
//   surface, within 1 cm), 0.5 mm axial noise, and 30 % of the pixels at depth discontinuities lost.
LabeledCloud viewOf(const Mesh& mesh, Sensor sensor, std::mt19937& rng, const ViewParams& view = {},
                    const LabelParams& labels = {});

// A model as Mian et al.'s: laser views from around the shape (eight from 35 deg above, four from 30 deg
// below, 0.45 m away), merged and thinned to one point per 1.5 mm voxel; only the outer surface (points only).
LabeledCloud scanAround(const Mesh& shape, std::mt19937& rng);

// Section 6.2's test, simulated: one object (a CAD-like shape, its whole surface sampled at 1.5 mm as the
// model; an assembly's model merged from twelve laser views around it, as its parts' inner faces are no surface) standing on a table at a known pose, with occluders in front of it (toward the camera) and a
// shape beside it, seen by one view.
struct PoseScene
{
    ShapeKind kind = ShapeKind::Box;
    pcl::PointCloud<pcl::PointXYZ> model; // the whole surface, in the model frame (at its centroid)
    // Rotations of the model frame that map the model onto itself within 3 mm (of the 24 that permute its
    // axes; the identity first): a pose off by one of them is as right as the truth.
    std::vector<Eigen::Matrix4f> symmetries;
    Eigen::Matrix4f truth = Eigen::Matrix4f::Identity(); // model frame -> scene (world) frame
    LabeledCloud view;                                   // the scene as the sensor gives it (world frame)
    Eigen::Vector3f camera = Eigen::Vector3f::Zero();    // the viewpoint
    // The share of the model's surface that the view does not see (self-occlusion included: Mian et al.'s
    // measure, 1 - visible area / total area).
    float occlusion = 0;
};

// Throws std::invalid_argument for a negative number of occluders.
PoseScene makePoseScene(ShapeKind kind, int occluders, Sensor sensor, std::mt19937& rng, const ViewParams& view = {});

// The i-th scene of the evaluation's and the benchmark's series: every other one an assembly, the others
// L, T, chamfered blocks and boxes in turn; 0-3 occluders in turn for each of the two.
struct PoseSeriesEntry
{
    ShapeKind kind;
    int occluders;
};
PoseSeriesEntry poseSeriesEntry(int i);

// Section 6.2's test on recorded data: an object cut from an organized scene (every object point is a
// scene point, as milk_color.pcd is of its Kinect scene) hidden step by step by a virtual occluder.
struct CutObject
{
    pcl::PointCloud<pcl::PointXYZ> scene;  // organized, the camera at the origin
    pcl::PointCloud<pcl::PointXYZ> model;  // the object's points, the frame at their centroid
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero(); // in the scene
    std::vector<size_t> pixels;            // the object's pixels in the scene
    int u0 = 0, u1 = 0, v0 = 0, v1 = 0;    // their bounding box
    float z_front = 0;                     // the object's nearest depth
};
// Throws std::invalid_argument when the scene is not organized or fewer than 3 object points are in it.
CutObject cutObject(const pcl::PointCloud<pcl::PointXYZ>& scene, const pcl::PointCloud<pcl::PointXYZ>& object);

struct OccludedView
{
    pcl::PointCloud<pcl::PointXYZ> scene; // the finite points, some moved onto the occluder
    pcl::PointCloud<pcl::PointXYZ> model; // the model moved by a random pose
    Eigen::Matrix4f truth = Eigen::Matrix4f::Identity(); // the model frame in the scene
    float occlusion = 0;                  // the share of the object's pixels behind the occluder
    int side = 0;                         // the occluder came from the left, right, top, bottom (0-3)
    float share = 0, occluder_depth = 0;
};
// View k of n: a plane 5-15 cm in front of the object (Kinect-like 1.5 mm noise on it), coming from side
// k % 4 over 0.9 k / (n - 1) of the object's box (the pixels' rays end on it), and the model in a random
// frame (a turn up to pi about a random axis, up to 10 cm away).
OccludedView occludedView(const CutObject& object, int k, int n, std::mt19937& rng);

} // namespace smx::datasets
