// VCCS supervoxels (Papon et al., the LCCP paper's [15]; deliverable appendix A.1) computed the way PCL's
// SupervoxelClustering computes them (same voxel grid, adjacency, normals, seeds, flow-constrained
// expansion and refinement, so that the labels match), but on a voxel hash filled per pixel, with
// neighbourhood moment sums instead of per-voxel index lists and with two threads where the steps are
// independent. Used by LccpSegmenter when LccpParams::implementation is Implementation::Organized.
// Works on unorganized clouds too (the pixel order is then just the point order).
#pragma once

#include <smx/lccp/lccp_segmenter.h>

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace smx::lccp {

struct SupervoxelSet
{
    std::vector<int32_t> point_voxel; // per input point: its voxel, -1 for NaN / no voxel
    std::vector<int32_t> voxel_owner; // per voxel: index into `labels` of its supervoxel, -1 for none
    std::vector<std::array<float, 3>> voxel_centroids, voxel_normals; // per voxel (normals after refinement)
    std::vector<int32_t> seed_voxels; // the initial seeds (VCCS seeding), in label order
    // Per supervoxel (in PCL's seed order): label (seed index + 1, as PCL numbers them), centroid, normal.
    std::vector<uint32_t> labels;
    std::vector<std::array<float, 3>> centroids;
    std::vector<std::array<float, 3>> normals;
    std::vector<std::pair<uint32_t, uint32_t>> adjacency; // indices into `labels`, a < b
    std::size_t voxels = 0;
    std::string warning; // set when the cloud could not be voxelized (nothing else is filled then)
    double seconds_voxels = 0, seconds_normals = 0, seconds_seeds = 0, seconds_expand = 0;
};

// `threads` workers for the independent steps (1 = all on the calling thread).
SupervoxelSet organizedSupervoxels(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud, const LccpParams& params,
                                   unsigned threads = 2);

} // namespace smx::lccp
