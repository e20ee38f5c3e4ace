// The Ros2Bridge's camera input: ROS 2 messages (idl/ros2/, another vendor's bytes) to the plain
// views of smx/ros2_bridge/point_cloud2.h, checked before anything is allocated for them, and the
// count of refused samples by kind (what the bridge shows as metrics camera_invalid and
// camera_invalid_kinds and logs once per kind).
#pragma once

#include <smx/ros2_bridge/point_cloud2.h>

#include <sensor_msgs.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace smx::ros2_bridge {

namespace ros_sensor = sensor_msgs::msg::dds_;

Cloud2View viewOf(const ros_sensor::PointCloud2_& m);
ImageView viewOf(const ros_sensor::Image_& m);
// CameraInfo's k: fx 0 cx / 0 fy cy / 0 0 1.
Intrinsics intrinsicsOf(const ros_sensor::CameraInfo_& m);

// A PointCloud2 into `xyz` (3 per point) and `rgb` (3 per point), resized to its width x height
// points only once checkCloud2 found it readable; on a problem both are left as they were.
Problem readCloud2(const ros_sensor::PointCloud2_& m, std::vector<float>& xyz, std::vector<uint8_t>& rgb);

// A depth and colour image pair with the intrinsics into `xyz` and `rgb`, likewise.
Problem readImages(const ros_sensor::Image_& depth, const ros_sensor::Image_& color, const Intrinsics& k,
                   double depthScale, std::vector<float>& xyz, std::vector<uint8_t>& rgb);

// Samples refused, by kind (thread-safe: the camera readers' listener thread and the status timer).
class Refusals
{
  public:
    // Counts one; true the first time of its kind (to be logged).
    bool count(const std::string& kind);
    uint64_t total() const;
    // "data size: 2, fields overlap: 1" (by kind name).
    std::string kinds() const;

  private:
    mutable std::mutex mutex_;
    uint64_t total_ = 0;
    std::map<std::string, uint64_t> byKind_;
};

} // namespace smx::ros2_bridge
