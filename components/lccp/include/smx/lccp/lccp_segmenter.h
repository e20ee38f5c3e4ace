// LCCP segmentation (Stein et al., "Object Partitioning using Local Convexity", in the deliverable's
// section 2.1 and its appendix A): supervoxels, a convexity graph, region growing and noise filtering,
// with an optional RANSAC ground-plane removal first (section III.C, robotic application).
// Plain data in, plain data out: no DDS. The PCL algorithm headers stay in the .cpp.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace smx::lccp {

// Appendix, Tab. II: the paper's two parameter sets for part segmentation.
enum class Preset { P1, P2 };

// Which supervoxel implementation computes appendix A.1: PCL's SupervoxelClustering (the reference), or
// organizedSupervoxels (organized_supervoxels.h: the same algorithm on a per-pixel voxel hash, two threads).
// LCCP itself (appendix A.2-A.4) is PCL's LCCPSegmentation in both.
enum class Implementation { Pcl, Organized };

struct LccpParams
{
    // Appendix, Tab. II, P1: voxel size v = 0.5 cm, seed (supervoxel) size s = 2 cm, n_filter = 3.
    float voxel_resolution = 0.005f; // m
    float seed_resolution = 0.02f;   // m
    unsigned n_filter = 3;           // segments of <= n_filter supervoxels are merged (appendix A.4)
    // Appendix A.1: only geometric features, spatial weight w_s = 1, normal weight w_n = 4, colour 0.
    float color_importance = 0.0f;
    float spatial_importance = 1.0f;
    float normal_importance = 4.0f;
    // PCL defaults otherwise on for organized clouds and changing the result a lot: set explicitly.
    // Off as in the authors' PCL example (example_lccp_segmentation.cpp).
    bool use_single_camera_transform = false;
    // VCCS (the paper's [15]) refinement: supervoxel centres re-seeded and voxels re-assigned, here twice,
    // as the authors' PCL example does with -refine. Without it a row of thin supervoxels along a concave
    // crease (voxel normals blended across the crease) can become its own segment. 0 = off.
    int supervoxel_refinement = 2;
    // Section III: beta_Thresh = 10 deg for all results (eq. 1).
    float concavity_tolerance_deg = 10.0f;
    // Appendix A.2, eq. 2-4: sanity criterion on.
    bool use_sanity_criterion = true;
    // PCL extensions by the same authors (not in this paper): smoothness check (threshold 0.1 as in
    // PCL's LCCP example) and k-convexity; k = 0 is the paper's plain convexity criterion (eq. 1).
    bool use_smoothness_check = true;
    float smoothness_threshold = 0.1f;
    unsigned k_factor = 0;
    // Section III.C: ground plane removed first with RANSAC; points within ground_distance of the plane
    // and behind it (seen from the camera at the origin) get label 0.
    bool remove_ground_plane = false;
    float ground_distance = 0.01f; // m
    int ground_ransac_iterations = 1000;
    // RANSAC hypotheses are scored on every k-th finite point, about this many, then refined by least
    // squares on all inliers; a hypothesis with more points behind it than in front is no ground plane.
    // 0: PCL's SACSegmentation on every finite point, without that check (the reference; 2.3 s on five_people.pcd).
    unsigned ground_sample_points = 4096;
    // Points farther than this (camera z) get label 0 before anything else; 0: no limit.
    float max_depth = 0.0f; // m
    // A warning when more than this fraction of the supervoxels are segments of their own (nothing
    // merged them: voxels too small for the point spacing, e.g. far points without the camera transform).
    float singleton_warning_fraction = 0.5f;
    // Clouds with fewer finite points than this give an empty segmentation and a warning.
    unsigned min_points = 100;
    // PCL's stays the default until the organized one is shown to match it (tools/bench segmentation).
    Implementation implementation = Implementation::Pcl;
    unsigned threads = 2; // workers of the organized implementation

    static LccpParams preset(Preset p);
    // Room-scale frames (0.5-5 m, components/lccp/README.md "Room-scale clouds"): P2's seeds and noise
    // filter, 1.5 cm depth-dependent voxels (single-camera transform), nothing beyond 5 m, the
    // floor removed as ground. Measured on data/pcl/five_people.pcd; on table tops it under-segments.
    static LccpParams roomScale();
};

// The median camera depth (z) of the finite points, from every `stride`-th point; 0 when none.
float medianDepth(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud, size_t stride = 7);

// "pcl" / "organized"; parseImplementation throws std::invalid_argument naming the allowed values.
const char* implementationName(Implementation i);
Implementation parseImplementation(const std::string& name);

struct Segment
{
    uint32_t label = 0;       // 1..N
    uint32_t points = 0;      // input points with this label
    uint32_t supervoxels = 0; // supervoxels merged into the segment
    std::array<float, 3> centroid{};
    std::array<float, 3> bbox_min{};
    std::array<float, 3> bbox_max{};
};

struct LccpResult
{
    std::vector<uint32_t> labels;  // one per input point, row-major like the input; 0 = unlabeled
    std::vector<Segment> segments; // sorted by label, labels 1..N
    std::vector<std::pair<uint32_t, uint32_t>> adjacency; // (a, b) with a < b
    std::size_t supervoxels = 0;
    std::size_t ground_points = 0;       // points removed as ground (0 when not asked or no plane found)
    std::array<float, 4> ground_plane{}; // n.x, n.y, n.z, d with n towards the camera (if found)
    bool ground_found = false;
    std::string warning; // non-empty when the segmentation was skipped or degraded
    double seconds_ground = 0, seconds_supervoxels = 0, seconds_lccp = 0;
};

// Section III.C's ground plane as segment() removes it, fitted once the points beyond max_depth (and, with
// the camera transform, those at z <= 0) are dropped.
struct GroundPlane
{
    bool found = false;
    std::array<float, 4> plane{}; // n.x, n.y, n.z, d with n towards the camera
    std::vector<uint8_t> removed; // per input point: 1 = on or behind the plane (label 0 in segment())
    std::size_t points = 0;       // points removed
    std::string warning;          // set when no plane was found
    double seconds = 0;
};

class LccpSegmenter
{
  public:
    LccpSegmenter() = default;
    explicit LccpSegmenter(const LccpParams& p) : params_(p) {}

    void setParams(const LccpParams& p) { params_ = p; }
    const LccpParams& params() const { return params_; }

    // Never throws for degenerate input (empty, all NaN, tiny): returns an empty result with a warning.
    LccpResult segment(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud) const;
    // Only the ground plane of segment() (whatever remove_ground_plane says): for tests and benchmarks.
    GroundPlane groundPlane(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud) const;

  private:
    LccpParams params_;
};

} // namespace smx::lccp
