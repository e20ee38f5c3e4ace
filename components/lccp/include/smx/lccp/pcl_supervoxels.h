// The organized supervoxels (organized_supervoxels.h) in the form PCL's LCCP takes supervoxels: a
// pcl::Supervoxel per label (centroid and normal, all LCCP reads of it) and the label adjacency in both
// directions. Includes PCL's supervoxel header: for the segmenter and its tests, not for wide use.
#pragma once

#include <smx/lccp/organized_supervoxels.h>

#include <pcl/segmentation/supervoxel_clustering.h>

#include <cstdint>
#include <map>

namespace smx::lccp {

struct PclSupervoxels
{
    std::map<uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> clusters;  // by label
    std::multimap<uint32_t, uint32_t> adjacency;                           // label -> label, both ways
};

inline PclSupervoxels toPclSupervoxels(const SupervoxelSet& sv)
{
    PclSupervoxels out;
    for (std::size_t i = 0; i < sv.labels.size(); ++i) {
        pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr s(new pcl::Supervoxel<pcl::PointXYZRGBA>);
        s->centroid_.x = sv.centroids[i][0], s->centroid_.y = sv.centroids[i][1], s->centroid_.z = sv.centroids[i][2];
        s->normal_.normal_x = sv.normals[i][0], s->normal_.normal_y = sv.normals[i][1];
        s->normal_.normal_z = sv.normals[i][2];
        out.clusters[sv.labels[i]] = s;
    }
    for (const auto& [a, b] : sv.adjacency) {
        out.adjacency.emplace(sv.labels[a], sv.labels[b]);
        out.adjacency.emplace(sv.labels[b], sv.labels[a]);
    }
    return out;
}

// PCL's supervoxels (`super`, made with the voxel and seed size) set up as the segmenter runs them
// (appendix A.1): the camera transform, the colour, spatial and normal importance, the cloud.
inline void configureSupervoxels(pcl::SupervoxelClustering<pcl::PointXYZRGBA>& super,
                                 const pcl::PointCloud<pcl::PointXYZRGBA>::Ptr& cloud, const LccpParams& p)
{
    super.setUseSingleCameraTransform(p.use_single_camera_transform);  // explicit: else PCL picks it by organized or not
    super.setInputCloud(cloud);
    super.setColorImportance(p.color_importance);
    super.setSpatialImportance(p.spatial_importance);
    super.setNormalImportance(p.normal_importance);
}

// Point i's supervoxel: its index into sv.labels, -1 for none (NaN, no voxel, or a voxel of no supervoxel).
inline int32_t supervoxelOfPoint(const SupervoxelSet& sv, std::size_t i)
{
    const int32_t v = sv.point_voxel[i];
    return v < 0 ? -1 : sv.voxel_owner[std::size_t(v)];
}

} // namespace smx::lccp
