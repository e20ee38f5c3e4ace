# Issue 10: the main scenario with LccpSegmenter's organized implementation (implementation:
# organized) instead of PCL's: the segmenter says which it uses, and the flow ends as with PCL's,
# three pushes and the evaluator's report.
name: organized_segmenter
timeout: 120
steps:
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: perception
      processes: [segmenter, verifier, evaluator, simulator]
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out", "segmenter.implementation=organized"]
  - wait: {components: all, state: connected, timeout: 30}
  - wait: {component: segmenter, where: {properties.implementation: organized, metrics.segments: {ge: 1}}, timeout: 30}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 60}
  - run: {command: [grep, -c, coverage, "${tmp}/eval_out/report.json"], stdout: {matches: "^[1-9]"}}
