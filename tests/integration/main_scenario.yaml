# The deliverable's main data flow end to end: every component connected, the clouds segmented,
# the pushes done, verified objects published and the evaluator's report written. The simulator
# starts last, once this script's readers are matched, so that no message of the flow is missed.
name: main_scenario
timeout: 120
steps:
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: perception
      processes: [segmenter, verifier, evaluator]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
  - watch: {topic: /perception/lccp/segments, type: SegmentGraph, as: segments, sequence: cloud_seq, writers: 1}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - watch: {topic: /perception/push/verified, type: VerifiedObject, as: verified, where: {verified: true}, writers: 1}
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
  - wait: {components: all, state: connected, timeout: 30}
  - expect: {watch: segments, count: {ge: 1}, within: 30}
  - expect: {watch: pushes, count: {ge: 3}, within: 60}
  - expect: {watch: verified, count: {ge: 1}, within: 30}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 10}
  - run: {command: [test, -s, "${tmp}/eval_out/report.json"]}
  - run: {command: [grep, -c, coverage, "${tmp}/eval_out/report.json"], stdout: {matches: "^[1-9]"}}
