# SIGKILL of a random host of the main scenario every ~3 s for a minute (issue 9): each comes back
# (restart: on-failure), and after the chaos the run still completes: every component connected,
# a fresh verifier pushing until it is done, a verified object, the evaluator's report written.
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
  # A fresh start of the verifier begins the pushes again from the current scene. Counted by the new
  # verifier itself: a watch here could match its writers after its first pushes (with zero-copy
  # clouds its four pushes took 1.1 s in CI, and a watch saw 2 of them).
  - kill: {process: verifier, signal: KILL, as: last}
  - wait: {component: verifier, state: connected, where: {pid: {ne: "${last.pid}"}}, timeout: 30}
  - wait: {component: verifier, where: {pid: {ne: "${last.pid}"}, metrics.done: "true", metrics.pushes: {ge: 1}}, timeout: 60}
  - wait: {component: evaluator, where: {ports.verified.count: {ge: 1}}, timeout: 10}
  - run: {command: [test, -s, "${tmp}/eval_out/report.json"]}
  - run: {command: [grep, -c, "killed by signal 9", "${tmp}/perception.log"], stdout: {matches: "^[1-9][0-9]*\\s*$"}}
