# Bad configurations and bad ROS 2 input of the Ros2Bridge (tests/integration/ros2_bridge_bad_input.yaml):
# two bridges that must fail in onInit with their reason, beside one that works, fed a PointCloud2
# it cannot read and then one it can, segmented by LCCP.
scenario: ros2_bridge_bad
components:
  - name: bad_name
    type: Ros2Bridge
    properties: {cloud_ros_topic: /camera-points}
    inputs: {cloud: /bad/points}
  - name: bad_images
    type: Ros2Bridge
    properties: {camera_depth_ros_topic: /camera/depth/image_raw}
  - name: camera
    type: Ros2Bridge
    properties: {camera_points_ros_topic: /camera/depth/color/points}
    outputs: {camera: /camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties: {preset: P1, remove_ground_plane: true}
    inputs: {cloud: /camera/points}
    outputs: {labels: /perception/lccp/labels, segments: /perception/lccp/segments}
