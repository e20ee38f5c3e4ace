# The HandTracker component end to end over DDS: the simulated hand approaches the can along its centred
# grasp; the tracker publishes a camera-frame hand (palm and four fingertips) per image, stamped as the image,
# and reports the marker found. Accuracy is the unit tests' and the benchmark's business.
name: hand_tracker_dds
timeout: 120
steps:
  - launch: {scenario: hand_tracker_dds_scenario.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected, timeout: 30}
  - watch: {topic: /ht/hand, as: tracked, type: HandPose, writers: 1, every: {header.frame_id: camera, header.source: tracker}}
  - publish:
      topic: /ht/grasp
      type: GraspCommand
      data:
        header: {frame_id: world}
        pregrasp: {position: {x: 0.148, y: 0.05, z: 0.061}, orientation: {z: 1, w: 0}}
        grasp: {position: {x: 0.048, y: 0.05, z: 0.061}, orientation: {z: 1, w: 0}}
        speed: 0.05
  - expect: {watch: tracked, count: {ge: 15}, within: 60}
  - wait: {component: tracker, where: {metrics.marker_found: "true", metrics.tracked: "true"}, timeout: 10}
