// ECSAD over a whole cloud, PCL style (setters, compute()): uniform down-sampling to the resolution,
// support radius five times it, one descriptor at every down-sampled point with the down-sampled cloud
// as support (section 3), normals turned toward the viewpoint. The per-point algorithm is descriptor.h.
#pragma once

#include <smx/ecsad/descriptor.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

namespace smx::ecsad {

struct EstimationParams
{
    // Section 4: "a point cloud resolution of 4 mm, a support radius of 20 mm"; section 3: the radius
    // "five times the down-sampling resolution". support_radius 0 means 5 x resolution.
    float resolution = 0.004f; // m; 0: no down-sampling
    float support_radius = 0;  // m
    // Section 3: "For scenes, this is done by rotating the scene normals towards a viewpoint".
    Eigen::Vector3f viewpoint = Eigen::Vector3f::Zero();
    // Points with fewer support points than this (the centre excluded) get no descriptor (valid false).
    int min_support = 5;
    // Points described in parallel by this many threads (OpenMP; 0: one per core). The result does not
    // depend on it.
    int threads = 1;
    // Keep each point's this many closest support points (itself first) from the descriptor's own
    // neighbour search, for the smoothing of section 4 without a second search (0: none).
    int keep_nearest = 0;
    EcsadParams descriptor;

    float radius() const { return support_radius > 0 ? support_radius : 5 * resolution; }
};

struct EcsadPoint
{
    Ecsad ecsad;                 // the canonical descriptor (concave flip), frame, curvature
    Eigen::Vector3f normal;      // the frame's z turned toward the viewpoint
    bool normal_flipped = false; // the viewpoint normal is -ecsad.frame.z
    bool valid = false;

    // Section 3: "If the normal signs are changed, the descriptors are updated": with the normal turned,
    // every angle a becomes pi - a, so every sum s becomes 2 pi - s. For matching (pose estimation); edge
    // detection uses the canonical values.
    std::vector<float> orientedValues() const;
};

struct EcsadCloud
{
    pcl::PointCloud<pcl::PointXYZ> points; // the down-sampled points, one descriptor each
    std::vector<EcsadPoint> descriptors;
    // With keep_nearest k: point i's k closest points within the support radius, nearest first, at
    // nearest[i * k ...], -1 where the support held fewer.
    int nearest_k = 0;
    std::vector<int> nearest;
};

class EcsadEstimation
{
  public:
    explicit EcsadEstimation(EstimationParams params = {});
    // Throws std::invalid_argument for a negative resolution or a radius that is not positive.
    void setParams(const EstimationParams& params);
    const EstimationParams& params() const { return params_; }
    void setInputCloud(pcl::PointCloud<pcl::PointXYZ>::ConstPtr cloud) { input_ = std::move(cloud); }
    // Non-finite points are dropped first. Throws std::invalid_argument without an input cloud.
    void compute(EcsadCloud& output) const;

  private:
    EstimationParams params_;
    pcl::PointCloud<pcl::PointXYZ>::ConstPtr input_;
};

} // namespace smx::ecsad
