# SIGKILL of a random host of the main scenario every ~3 s for a minute (issue 9): each comes back
# (restart: on-failure), and after the chaos the run still completes: every component connected,
# three pushes, a verified object, the verifier done and the evaluator's report written.
name: chaos_main_scenario
timeout: 170
steps:
  - launch:
      scenario: ../../scenarios/lccp_push_verification.yaml
      name: perception
      cwd: ${source_dir}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
  - wait: {components: all, state: connected, timeout: 30}
  - chaos: {processes: [simulator, segmenter, verifier, evaluator], every: 3, for: 60, signal: KILL, seed: 7, timeout: 70, as: chaos}
  # Every host back; then the flow runs once more to its end.
  - wait: {components: all, state: connected, timeout: 40}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - watch: {topic: /perception/push/verified, type: VerifiedObject, as: verified, where: {verified: true}, writers: 1}
  # A fresh start of the verifier begins the pushes again from the current scene.
  - kill: {process: verifier, signal: KILL, as: last}
  - wait: {component: verifier, state: connected, where: {pid: {ne: "${last.pid}"}}, timeout: 30}
  - expect: {watch: pushes, count: {ge: 3}, within: 60}
  - expect: {watch: verified, count: {ge: 1}, within: 30}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 30}
  - run: {command: [test, -s, "${tmp}/eval_out/report.json"]}
  - run: {command: [grep, -c, "killed by signal 9", "${tmp}/perception.log"], stdout: {matches: "^[1-9][0-9]*\\s*$"}}
