# Issue 25: what goes wrong around a Ros2Bridge is named, and stops nothing else: a property that
# is not a ROS 2 topic name and an incomplete depth/colour/info triple fail those bridges in onInit
# with the reason; a PointCloud2 without z (from the Cyclone DDS client) is dropped by the camera
# bridge, which stays connected and reads the next, good ones, which LCCP answers.
# Of the good ones at least 2 of 3 must be answered, not all: the segmenter has published nothing
# before, and a Cyclone DDS volatile reader can miss the first sample of a Fast DDS writer with an
# empty history (the writer's only heartbeat before it can come before Cyclone knows the writer;
# Cyclone then starts the reader's history at the heartbeat that comes with the sample and acknowledges
# the sample unread: traced here, "ACKNACK 2/0" for sample 1). Every later sample is received.
name: ros2_bridge_bad_input
timeout: 120
steps:
  - launch: {scenario: scenarios/ros2_bridge_bad.yaml, cwd: "${source_dir}"}
  - wait: {component: bad_name, state: failed, where: {last_error: {contains: "'/camera-points' is not a ROS 2 topic name: character '-'"}}}
  - wait: {component: bad_images, state: failed, where: {last_error: {contains: "go together: set all three"}}}
  - wait: {components: [camera, segmenter], state: connected}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}", --layout, no-z,
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "1", --timeout, "5"]
      expect_exit: 1
      stdout: {contains: "0 of 1 clouds answered"}
      timeout: 40
  - wait: {component: camera, state: connected, where: {metrics.camera_in: {eq: "0"}}}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", ros2-publish-pcd, --domain, "${domain}",
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/depth/color/points,
                --answers, /perception/lccp/labels, --count, "3", --min-answered, "2", --timeout, "10"]
      stdout: {matches: "[23] of 3 clouds answered with labels"}
      timeout: 90
  - wait: {components: [camera, segmenter], state: connected}
