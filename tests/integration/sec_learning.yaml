# The SEC chain over DDS in four processes: 24 generated recordings played as scene graphs, one
# event chain per recording (raw and de-noised), one learner label per chain with tau in 0..100 and
# at least one model, and one classifier answer per chain. Learning quality is smx eval's business.
name: sec_learning
timeout: 120
steps:
  - launch: {scenario: ../../scenarios/sec_learning.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected, timeout: 30}
  - watch: {topic: /sec/raw, as: raw, type: SecMatrix, sequence: recording}
  - watch: {topic: /sec/labels, as: labels, type: SecLabel, sequence: recording, every: {tau: {ge: 0, le: 100}, models: {ge: 1}}}
  - watch: {topic: /sec/classes, as: classes, type: SecLabel, sequence: recording}
  - expect: {watch: labels, count: {ge: 24}, within: 90, no_duplicates: true}
  - expect: {watch: raw, count: {ge: 24}, within: 5, no_duplicates: true}
  - expect: {watch: classes, count: {ge: 24}, within: 5, no_duplicates: true}
