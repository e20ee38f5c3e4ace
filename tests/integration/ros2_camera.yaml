# Issue 25: the main flow with its camera from a ROS 2 topic (tests/integration/scenarios/
# ros2_camera_main.yaml): the simulator's cloud leaves through one Ros2Bridge, a ROS 2 program
# (the Cyclone DDS client, as a camera driver) relays it on rt/camera/depth/color/points, and a
# second Ros2Bridge brings it in for the segmenter and the verifier, which push and verify as on
# one machine (it pairs each push result with the cloud it names, by stamp, whichever comes first).
# The simulator streams its frame at 2 Hz: a Cyclone DDS reader can miss the first sample of a
# writer that has sent nothing before (the bridge's ROS 2 writer), and the flow would wait for a
# frame that never came (seen in a fresh-clone CI run). Then the client publishes a real Kinect cloud from a PCD as a PointCloud2 (x y z rgb,
# point_step 16, as ROS 2 drivers do) and LCCP answers it with labels of its stamp and its points.
name: ros2_camera
timeout: 180
steps:
  - launch:
      scenario: scenarios/ros2_camera_main.yaml
      name: perception
      processes: [ros2_out, ros2_in, segmenter, verifier, evaluator]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
  - wait: {components: [ros2_out, ros2_in], state: connected}
  - spawn:
      name: relay
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-relay, --domain, "${domain}", --in, /sim/camera/points,
                --out, /camera/depth/color/points, --count, "0", --timeout, "150"]
  - wait: {component: ros2_out, where: {metrics.ros2_subscribers: {ge: 1}}, timeout: 30}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - launch:
      scenario: scenarios/ros2_camera_main.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
      set: [simulator.rate_hz=2]
  - expect: {watch: pushes, count: {ge: 3}, within: 90}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 60}
  # As good as on one machine (coverage 0.985, false positives 0.000 after 3 pushes there).
  - wait: {component: evaluator, where: {metrics.pushes: {ge: 3}, metrics.coverage: {ge: 0.9}}, timeout: 20}
  - wait: {component: ros2_in, where: {metrics.camera_in: {ge: 4}}, timeout: 10}
  - stop: {name: relay, expect_exit: 0}
  - run: {command: [cat, "${tmp}/relay.log"], stdout: {matches: "([4-9]|[1-9][0-9]+) PointCloud2 640x480 from rt/sim/camera/points to rt/camera/depth/color/points"}}
  - spawn:
      name: pcd
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}",
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd",
                --topic, /camera/depth/color/points, --answers, /perception/lccp/labels, --count, "2",
                --timeout, "40"]
  - join: {name: pcd, stdout: {contains: "2 of 2 clouds answered with labels"}, timeout: 100}
