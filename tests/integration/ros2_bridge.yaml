# Issue 25: the main scenario mirrored to ROS 2 (scenarios/ros2_bridge.yaml), read by a ROS 2
# program built without ROS 2: the Cyclone DDS client with types from idl/ros2/. It pairs every
# sensor_msgs/PointCloud2 on rt/camera/points and rt/perception/lccp/labels with the smx cloud of
# the same stamp and checks the layout (x y z rgb FLOAT32 [label UINT32], point_step, row_step,
# is_dense), the frame id and every point; the hypotheses and the verified object arrive as
# labeled points. The readers are up before the simulator starts; the simulator streams its frame
# at 2 Hz, so that the pairs do not hang on the first frames (a Cyclone reader of the simulator's new
# writer misses what it sends before they have matched).
name: ros2_bridge
timeout: 150
steps:
  - launch:
      scenario: ../../scenarios/ros2_bridge.yaml
      name: perception
      processes: [segmenter, verifier, evaluator, ros2]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
  - wait: {component: ros2, state: connected}
  - spawn:
      name: clouds
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-mirror, --domain, "${domain}", --smx-topic,
                /camera/points, --ros-topic, /camera/points, --count, "3", --timeout, "90"]
  - spawn:
      name: labels
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-mirror, --domain, "${domain}", --smx-topic,
                /perception/lccp/labels, --ros-topic, /perception/lccp/labels, --labeled, "1", --count, "3",
                --timeout, "90"]
  - spawn:
      name: hypotheses
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-points, --domain, "${domain}", --ros-topic,
                /perception/push/hypotheses, --count, "2", --timeout, "90"]
  - spawn:
      name: verified
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-points, --domain, "${domain}", --ros-topic,
                /perception/push/verified, --count, "2", --timeout, "90"]
  # Every Cyclone reader matched the bridge's writers (4 topics; the two mirror checks also read smx).
  - wait: {component: ros2, where: {metrics.ros2_subscribers: {ge: 4}}, timeout: 30}
  - launch:
      scenario: ../../scenarios/ros2_bridge.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
      set: [simulator.rate_hz=2]
  - join: {name: clouds, stdout: {contains: "3 of 3 PointCloud2 checked against /camera/points, 0 wrong"}, timeout: 90}
  - join: {name: labels, stdout: {contains: "3 of 3 PointCloud2 checked against /perception/lccp/labels, 0 wrong"}, timeout: 60}
  - join: {name: hypotheses, stdout: {contains: "2 of 2 PointCloud2 on rt/perception/push/hypotheses, 0 wrong"}, timeout: 60}
  - join: {name: verified, stdout: {contains: "2 of 2 PointCloud2 on rt/perception/push/verified, 0 wrong"}, timeout: 60}
  - wait: {component: verifier, where: {metrics.done: "true"}, timeout: 60}
