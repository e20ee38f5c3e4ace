// The Ros2Bridge's parameters, each default once (its properties are declared from this struct).
#pragma once

#include <cstdint>
#include <string>

namespace smx::ros2_bridge {

struct BridgeParams
{
    // ROS_DOMAIN_ID of the ROS 2 side; -1: the domain of the host that runs the bridge.
    int64_t ros_domain = -1;
    // Mirrored inputs: the ROS 2 topic of each ("": the smx topic the port is wired to, which already
    // has ROS's form, e.g. /camera/points; on DDS it is rt/camera/points).
    std::string cloud_ros_topic;
    std::string labels_ros_topic;
    std::string image_ros_topic;
    std::string pose_ros_topic;
    std::string hypotheses_ros_topic;
    std::string verified_ros_topic;
    // Camera in, published on the `camera` output: a ROS 2 camera driver's organized PointCloud2
    // (realsense2_camera: /camera/depth/color/points), or else a depth and colour Image pair of one
    // stamp with the CameraInfo of the depth image (realsense2_camera: /camera/aligned_depth_to_color/
    // image_raw, /camera/color/image_raw, /camera/aligned_depth_to_color/camera_info).
    std::string camera_points_ros_topic;
    std::string camera_depth_ros_topic;
    std::string camera_color_ros_topic;
    std::string camera_info_ros_topic;
    // Camera readers reliable (ROS 2's default publisher profile; lost fragments of large clouds are
    // repaired) or best effort (to match a driver that publishes with the sensor-data profile).
    bool camera_reliable = true;
    // Metres per unit of a 16UC1 depth image (ROS REP 118: millimetres).
    double depth_scale = 0.001;
    // header.frame_id of the clouds from ROS 2 ("": the ROS message's frame_id).
    std::string frame_id;
    // How long hypotheses and verified objects wait for the cloud they name before they are dropped.
    double pairing_timeout_s = 2.0;
};

}  // namespace smx::ros2_bridge
