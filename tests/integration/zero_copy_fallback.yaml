# Issue 10: where the zero-copy path is not there, ports fall back to the serialized one by
# themselves. The perception processes run with SMX_ZERO_COPY=on, the simulator with it off: its clouds reach the segmenter and the
# verifier serialized (no companion matched, nothing counted zero-copy), while the segmenter's
# labels, between processes that have the path, still go zero-copy; the flow is the main scenario's.
name: zero_copy_fallback
timeout: 150
steps:
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: perception
      processes: [segmenter, verifier, evaluator]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
      env: {SMX_ZERO_COPY: "on"}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
      env: {SMX_ZERO_COPY: "off"}
  - wait: {components: all, state: connected, timeout: 30}
  - expect: {watch: pushes, count: {ge: 3}, within: 60}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 20}
  - wait: {component: simulator, where: {ports.cloud.zero_copy_matched: 0, ports.cloud.zero_copy: 0, ports.cloud.count: {ge: 4}}, timeout: 5}
  - wait: {component: segmenter, where: {ports.cloud.zero_copy: 0, ports.cloud.count: {ge: 4}, ports.labels.zero_copy: {ge: 4}}, timeout: 5}
  # The first labels after the verifier matched may come serialized only (the best-effort companion
  # reader not matched yet; the serialized copy goes too for a fresh companion): most come zero-copy.
  - wait: {component: verifier, where: {ports.cloud.zero_copy: 0, ports.labels.count: {ge: 4}, ports.labels.zero_copy: {ge: 2}}, timeout: 5}
