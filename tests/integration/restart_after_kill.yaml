# The segmenter's host killed with SIGKILL is restarted by smx run (restart: on-failure) and the
# flow resumes: a new pid reports connected and segments come again.
name: restart_after_kill
timeout: 60
steps:
  - launch: {scenario: scenarios/stream_lccp.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected}
  - expect: {topic: /perception/lccp/segments, count: {ge: 5}, within: 5}
  - kill: {component: segmenter, signal: KILL, as: killed}
  - wait: {component: segmenter, state: connected, where: {pid: {ne: "${killed.pid}"}}, timeout: 20}
  - expect: {topic: /perception/lccp/segments, count: {ge: 30}, within: 10, no_loss: true, sequence: cloud_seq}
  - run: {command: [grep, -E, "host 'segmenter' .* killed by signal 9 .*; restarting in", "${tmp}/stream_lccp.log"]}
