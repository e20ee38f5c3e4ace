# The main scenario (lccp_push_verification.yaml) mirrored to ROS 2 by a Ros2Bridge: the camera
# cloud, LCCP's labels, the object hypotheses and the verified object as sensor_msgs/PointCloud2,
# the pusher's pose as geometry_msgs/PoseStamped, on DDS topics rt/<name> of the same domain, so
# that `ros2 topic list` shows them and rviz2 draws them (ROS_DOMAIN_ID = the smx domain).
#   smx run scenarios/ros2_bridge.yaml
scenario: ros2_bridge
include: [lccp_push_verification.yaml]
components:
  - name: ros2
    type: Ros2Bridge
    restart: on-failure
    inputs:
      cloud: /camera/points
      labels: /perception/lccp/labels
      hypotheses: /perception/push/hypotheses
      verified: /perception/push/verified
      pose: /robot/hand
