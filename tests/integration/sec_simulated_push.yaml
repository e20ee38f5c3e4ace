# SEC on simulated scenes over DDS: a push of the first box of boxes_in_row into the second becomes one
# recording of ground-truth scene graphs (before, along the push, after); the extractor's raw chain
# has the pusher's row and the boxes' row, the de-noised one keeps at least the pusher's, and the
# learner starts a model from it.
name: sec_simulated_push
timeout: 120
steps:
  - launch: {scenario: ../../scenarios/sec_simulated_pushing.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected, timeout: 30}
  - watch: {topic: /simsec/raw, as: raw, type: SecMatrix, every: {recording: 1, rows: {ge: 2}, denoised: false}}
  - watch: {topic: /simsec/chains, as: chains, type: SecMatrix, every: {recording: 1, rows: {ge: 1}, denoised: true}}
  - watch: {topic: /simsec/labels, as: labels, type: SecLabel, every: {recording: 1, new_model: true, models: 1}}
  # The extractor's writer must know the learner's reader (and this script's) before the one chain
  # goes out: a reader that has matched the writer is not yet always matched by it (the learner
  # missed the chain once in a fresh-clone CI run, 0 labels).
  - wait: {component: extractor, where: {ports.denoised.matched: {ge: 2}}, timeout: 10}
  - wait: {component: simulator, where: {ports.scene_graph.matched: {ge: 1}}, timeout: 10}
  - publish:
      topic: /simsec/push
      type: PushCommand
      data:
        header: {frame_id: world}
        target_id: 1
        contact_point: {x: -0.12, y: 0.0, z: 0.03}
        direction: {x: 1.0, y: 0.0, z: 0.0}
        distance: 0.10
        speed: 0.10
  - expect: {watch: raw, count: {eq: 1}, within: 30}
  - expect: {watch: chains, count: {eq: 1}, within: 5}
  - expect: {watch: labels, count: {eq: 1}, within: 5}
