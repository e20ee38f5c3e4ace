// PCL called directly: the reference the LccpSegmenter component is measured against.
#include "lccp_direct.h"

#include "bench_process.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/common/point_tests.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <limits>
#include <map>
#include <set>

namespace smx::bench {

namespace {

using Point = pcl::PointXYZRGBA;

// LCCP paper, section III.C: the dominant plane by RANSAC; what lies on it or behind it (seen from
// the camera at the origin) is removed (set to NaN, so that the pixels keep their place).
size_t removeGround(pcl::PointCloud<Point>& cloud, const lccp::LccpParams& p)
{
    pcl::PointIndices::Ptr finite(new pcl::PointIndices);
    for (size_t i = 0; i < cloud.size(); ++i)
        if (pcl::isFinite(cloud[i])) finite->indices.push_back(static_cast<int>(i));
    pcl::SACSegmentation<Point> sac;
    sac.setOptimizeCoefficients(true);
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(p.ground_distance);
    sac.setMaxIterations(p.ground_ransac_iterations);
    sac.setInputCloud(pcl::PointCloud<Point>::ConstPtr(&cloud, [](const pcl::PointCloud<Point>*) {}));
    sac.setIndices(finite);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients plane;
    sac.segment(inliers, plane);
    if (inliers.indices.empty() || plane.values.size() != 4) return 0;
    const float s = plane.values[3] < 0 ? -1.0f : 1.0f; // normal towards the camera
    const float a = s * plane.values[0], b = s * plane.values[1], c = s * plane.values[2], d = s * plane.values[3];
    size_t removed = 0;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (int i : finite->indices) {
        Point& q = cloud[static_cast<size_t>(i)];
        if (a * q.x + b * q.y + c * q.z + d < p.ground_distance) {
            q.x = q.y = q.z = nan;
            ++removed;
        }
    }
    return removed;
}

} // namespace

DirectLccp segmentDirect(pcl::PointCloud<Point>::Ptr work, const lccp::LccpParams& p)
{
    DirectLccp r;
    work->is_dense = false;
    const auto start = Clock::now();
    auto t0 = start;
    if (p.remove_ground_plane) r.groundPoints = removeGround(*work, p);
    r.groundMs = millis(Clock::now() - t0);
    pcl::PointCloud<pcl::PointXYZL>::Ptr labeled;
    Clock::time_point done;
    {
        // LCCP paper, appendix A.1: the supervoxel adjacency graph.
        t0 = Clock::now();
        pcl::SupervoxelClustering<Point> super(p.voxel_resolution, p.seed_resolution);
        super.setUseSingleCameraTransform(p.use_single_camera_transform);
        super.setInputCloud(work);
        super.setColorImportance(p.color_importance);
        super.setSpatialImportance(p.spatial_importance);
        super.setNormalImportance(p.normal_importance);
        std::map<uint32_t, pcl::Supervoxel<Point>::Ptr> clusters;
        super.extract(clusters);
        // VCCS refinement (the authors' PCL example's -refine), as LccpParams::supervoxel_refinement.
        if (p.supervoxel_refinement > 0 && !clusters.empty())
            super.refineSupervoxels(p.supervoxel_refinement, clusters);
        std::multimap<uint32_t, uint32_t> adjacency;
        super.getSupervoxelAdjacency(adjacency);
        r.supervoxels = clusters.size();
        r.supervoxelsMs = millis(Clock::now() - t0);
        if (clusters.empty()) return r;

        // Appendix A.2-A.4: convexity (eq. 1-5), region growing, noise filter; labels back on the points.
        t0 = Clock::now();
        pcl::LCCPSegmentation<Point> lccp;
        lccp.setConcavityToleranceThreshold(p.concavity_tolerance_deg);
        lccp.setSanityCheck(p.use_sanity_criterion);
        lccp.setSmoothnessCheck(p.use_smoothness_check, p.voxel_resolution, p.seed_resolution, p.smoothness_threshold);
        lccp.setKFactor(p.k_factor);
        lccp.setMinSegmentSize(p.n_filter);
        lccp.setInputSupervoxels(clusters, adjacency);
        lccp.segment();
        labeled = super.getLabeledCloud();
        lccp.relabelCloud(*labeled);
        done = Clock::now();
        r.lccpMs = millis(done - t0);
    } // PCL's octree, supervoxels and graph freed here: part of the call's cost
    const auto freed = Clock::now();
    r.teardownMs = millis(freed - done);
    r.totalMs = millis(freed - start);

    std::set<uint32_t> labels;
    for (const auto& q : *labeled)
        if (q.label != 0) labels.insert(q.label);
    r.segments = labels.size();
    return r;
}

} // namespace smx::bench
