# A Ros2Bridge camera fed PointCloud2s it must refuse, beside LCCP (tests/integration/ros2_bridge_invalid.yaml).
scenario: ros2_bridge_invalid
components:
  - name: camera
    type: Ros2Bridge
    properties: {camera_points_ros_topic: /camera/depth/color/points}
    outputs: {camera: /camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties: {preset: P1, remove_ground_plane: true}
    inputs: {cloud: /camera/points}
    outputs: {labels: /perception/lccp/labels, segments: /perception/lccp/segments}
