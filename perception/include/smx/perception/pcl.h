// Conversions between smx point cloud messages and PCL point clouds.
#pragma once

// The fastddsgen TypeObject headers say `using namespace eprosima::fastrtps::types;`, whose
// operator==(T, const ReturnCode_t&) breaks Eigen (MapBase::checkSanity); smx/msg/types.h therefore
// leaves them out (only the generated registry includes them), so the order here does not matter.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <smx/msg/types.h>

#include <cstdint>
#include <vector>

namespace smx::perception {

// All functions copy. Layout is kept: width x height (organized when height > 1), points row-major.
// NaN coordinates pass through unchanged; PCL's is_dense is true only when every point is finite.
// Header: frame_id and stamp are carried over (PCL stamps are microseconds, so sub-us parts are lost).
// Malformed messages (xyz, rgb or labels of the wrong size) throw std::invalid_argument.
// The output is overwritten; its storage is reused when it is already large enough.

// Message -> PCL; alpha is set to 255.
void toPcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out);
// PCL -> message; alpha is dropped.
void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in, msg::PointCloud& out);

// Labeled message <-> PCL cloud with labels.
void toPcl(const msg::LabeledPointCloud& in, pcl::PointCloud<pcl::PointXYZRGBL>& out);
void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBL>& in, msg::LabeledPointCloud& out);

// Labeled message from a colour cloud and one label per point (labels.size() == in.size()).
void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in, const std::vector<uint32_t>& labels,
             msg::LabeledPointCloud& out);
// Labeled message -> colour cloud; the labels are dropped (but still checked for size).
void toPcl(const msg::LabeledPointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out);

}  // namespace smx::perception
