# The main flow with its camera coming from ROS 2 (tests/integration/ros2_camera.yaml): the
# simulator's cloud goes out to ROS 2 through one Ros2Bridge (rt/sim/camera/points), a ROS 2 program
# (the Cyclone DDS client, as a camera driver) relays it to rt/camera/depth/color/points, and a
# second Ros2Bridge brings that topic in as /ros2/camera/points, which the segmenter and the verifier
# read. The evaluator scores against the simulator's ground truth as in the main scenario.
scenario: ros2_camera_main
components:
  - name: simulator
    type: TabletopSimulator
    properties:
      scene: config/scenes/two_boxes.yaml
      seed: 1
    inputs: {push: /robot/push}
    outputs:
      cloud: /sim/camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
  - name: ros2_out
    type: Ros2Bridge
    inputs: {cloud: /sim/camera/points}
  - name: ros2_in
    type: Ros2Bridge
    properties:
      camera_points_ros_topic: /camera/depth/color/points
    outputs: {camera: /ros2/camera/points}
  - name: segmenter
    type: LccpSegmenter
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /ros2/camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
  - name: verifier
    type: PushVerifier
    inputs:
      cloud: /ros2/camera/points
      labels: /perception/lccp/labels
      push_result: /robot/push_result
    outputs:
      push: /robot/push
      hypotheses: /perception/push/hypotheses
      verified: /perception/push/verified
  - name: evaluator
    type: SegmentationEvaluator
    properties:
      output_dir: eval_out
    inputs:
      ground_truth: /camera/ground_truth
      labels: /perception/lccp/labels
      verified: /perception/push/verified
