# Issue 10: with SMX_ZERO_COPY=on, the main scenario's VGA clouds between its four processes on this
# machine go by the zero-copy path (data sharing, framework/src/plain_path.h), seen in the ports' status; a reader
# without companion (this script's watch, a plain DDS reader) gets them serialized meanwhile, and the
# components still get every cloud once (no duplicate segmentation); the flow ends as in main_scenario.
name: zero_copy_main_scenario
timeout: 150
steps:
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: perception
      processes: [segmenter, verifier, evaluator]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
      env: {SMX_ZERO_COPY: "on"}
  - watch: {topic: /perception/lccp/segments, type: SegmentGraph, as: segments, sequence: cloud_seq, writers: 1}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
      env: {SMX_ZERO_COPY: "on"}
  - wait: {components: all, state: connected, timeout: 30}
  # The camera cloud to the segmenter and the verifier, the labels to the verifier and the evaluator,
  # the ground truth to the evaluator: all zero-copy.
  - wait: {component: simulator, where: {ports.cloud.zero_copy_matched: 2, ports.cloud.zero_copy: {ge: 1}, ports.ground_truth.zero_copy: {ge: 1}}, timeout: 30}
  - wait: {component: segmenter, where: {ports.cloud.zero_copy: {ge: 1}, ports.labels.zero_copy_matched: 2, ports.labels.zero_copy: {ge: 1}}, timeout: 30}
  - wait: {component: verifier, where: {ports.cloud.zero_copy: {ge: 1}, ports.labels.zero_copy: {ge: 1}}, timeout: 30}
  - wait: {component: evaluator, where: {ports.labels.zero_copy: {ge: 1}, ports.ground_truth.zero_copy: {ge: 1}}, timeout: 30}
  # A reader of the camera cloud without companion: the simulator sends its frame again for a new
  # reader, serialized for this one and zero-copy for the others.
  - watch: {topic: /camera/points, type: PointCloud, as: clouds, writers: 1}
  - expect: {watch: clouds, count: {ge: 1}, within: 30}
  - expect: {watch: pushes, count: {ge: 3}, within: 60}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 20}
  # Every cloud segmented once: a cloud delivered by both ways would give a second SegmentGraph of
  # the same cloud_seq.
  - expect: {watch: segments, count: {ge: 4}, no_duplicates: true, within: 10}
  - wait: {component: segmenter, where: {ports.cloud.drops: 0}, timeout: 5}
  - run: {command: [test, -s, "${tmp}/eval_out/report.json"]}
