// The baseline of the LCCP benchmark: PCL's SACSegmentation, SupervoxelClustering and
// LCCPSegmentation called directly, with the parameters of smx::lccp::LccpParams, and nothing else
// (no copies into messages, no per-segment statistics).
#pragma once

#include <smx/lccp/lccp_segmenter.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>

namespace smx::bench {

struct DirectLccp
{
    size_t segments = 0; // distinct non-zero labels after LCCP's relabelCloud
    size_t supervoxels = 0;
    size_t groundPoints = 0;
    double groundMs = 0, supervoxelsMs = 0, lccpMs = 0;
    double teardownMs = 0; // freeing PCL's supervoxel octree and graphs
    double totalMs = 0;    // all of the above, start to end
};

// Segments `work` in place (ground points become NaN). The caller passes a fresh copy of the cloud
// each time; the copy is not part of the measurement.
DirectLccp segmentDirect(pcl::PointCloud<pcl::PointXYZRGBA>::Ptr work, const lccp::LccpParams& p);

} // namespace smx::bench
