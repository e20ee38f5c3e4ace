# Issue 26: malformed PointCloud2s of another vendor (Cyclone DDS) are refused at the Ros2Bridge's
# camera input, each counted by the rule it breaks (metrics camera_invalid and camera_invalid_kinds;
# PortStatus.invalid of the bridge's port "ROS 2 <topic>")
# and logged once per kind; the bridge stays connected and a good cloud after them is segmented.
# Of the 2 good ones 1 must be answered, not both (a Cyclone volatile reader can miss the first
# sample of the segmenter: tests/integration/ros2_bridge_bad_input.yaml).
name: ros2_bridge_invalid
timeout: 150
steps:
  - launch: {scenario: scenarios/ros2_bridge_invalid.yaml, name: bridge, cwd: "${source_dir}"}
  - wait: {components: [camera, segmenter], state: connected, timeout: 40}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}", --layout, short-step,
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "2", --timeout, "3"]
      expect_exit: 1
      stdout: {contains: "0 of 2 clouds answered"}
      timeout: 40
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}", --layout, short-data,
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "1", --timeout, "3"]
      expect_exit: 1
      stdout: {contains: "0 of 1 clouds answered"}
      timeout: 40
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}", --layout, overlap,
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "1", --timeout, "3"]
      expect_exit: 1
      stdout: {contains: "0 of 1 clouds answered"}
      timeout: 40
  - wait:
      component: camera
      state: connected
      where:
        metrics.camera_in: {eq: "0"}
        metrics.camera_invalid: {eq: "4"}
        metrics.camera_invalid_kinds: {eq: "data size: 1, field past point_step: 2, fields overlap: 1"}
        # The ROS 2 topic as a port of the bridge in its ComponentStatus, counted as smx's inputs are.
        "ports.ROS 2 /camera/depth/color/points.invalid": {eq: 4}
        "ports.ROS 2 /camera/depth/color/points.count": {eq: 4}
      timeout: 20
  # Logged once per kind: the second short-step cloud is counted, not logged again.
  - run:
      command: [grep, -c, "PointCloud2 refused (field past point_step): fields: 'rgb' at offset 12 ends past point_step 12", "${tmp}/bridge.log"]
      stdout: {matches: "^1\\s*$"}
  - run:
      command: [grep, -c, "PointCloud2 refused (data size): data holds", "${tmp}/bridge.log"]
      stdout: {matches: "^1\\s*$"}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}",
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "2", --min-answered, "1", --timeout, "10"]
      stdout: {matches: "[12] of 2 clouds answered with labels"}
      timeout: 90
  - wait: {component: camera, state: connected, where: {metrics.camera_invalid: {eq: "4"}}}
