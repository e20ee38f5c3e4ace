# Issue 26: a foreign writer's (Cyclone DDS) PointCloud whose width x height does not match its
# points is refused at the segmenter's input by smx's validation (smx/msg/validate.h), counted in
# that port's PortStatus.invalid under kind "xyz size" and logged once; the segmenter stays
# connected and answers a good cloud after them.
name: cyclone_invalid_cloud
timeout: 150
steps:
  - launch: {scenario: scenarios/ros2_bridge_invalid.yaml, name: flow, cwd: "${source_dir}"}
  - wait: {components: [camera, segmenter], state: connected, timeout: 40}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", publish-pcd, --domain, "${domain}", --layout, bad-size,
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/points,
                --answers, /perception/lccp/labels, --count, "2", --timeout, "3"]
      expect_exit: 1
      stdout: {contains: "0 of 2 clouds answered"}
      timeout: 40
  - wait: {component: segmenter, state: connected, where: {ports.cloud.invalid: 2, ports.cloud.invalid_kinds.xyz size: 2}, timeout: 20}
  - run:
      command: [grep, -c, "\\[segmenter\\] input 'cloud' .*xyz size: xyz holds", "${tmp}/flow.log"]
      stdout: {matches: "^1\\s*$"}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", publish-pcd, --domain, "${domain}",
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /camera/points,
                --answers, /perception/lccp/labels, --count, "2", --min-answered, "1", --timeout, "10"]
      stdout: {matches: "[12] of 2 clouds answered with labels"}
      timeout: 90
  - wait: {component: segmenter, state: connected, where: {ports.cloud.invalid: 2}}
