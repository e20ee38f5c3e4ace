# LCCP on a ROS 2 robot's camera: the Ros2Bridge subscribes to the camera driver's organized
# PointCloud2 (realsense2_camera: /camera/depth/color/points; openni2_camera:
# /camera/depth_registered/points; override with --set ros2.camera_points_ros_topic=...) and
# publishes it as /camera/points; LCCP segments it and its labels go back to ROS 2 as
# rt/perception/lccp/labels (PointCloud2 with a `label` field, for rviz2).
#   smx run scenarios/lccp_ros2_camera.yaml --domain $ROS_DOMAIN_ID
scenario: lccp_ros2_camera
components:
  - name: ros2
    type: Ros2Bridge
    properties:
      camera_points_ros_topic: /camera/depth/color/points
    inputs: {labels: /perception/lccp/labels}
    outputs: {camera: /camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
