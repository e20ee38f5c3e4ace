# The EdgeDetector over DDS on the simulator's Kinect-like cloud of two boxes: the shipped forest loads,
# every cloud gives thinned edge points (the boxes' edges and their contact lines with the table).
name: edge_detection
timeout: 120
steps:
  - launch: {scenario: ../../scenarios/edge_detection.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected, timeout: 30}
  - watch:
      topic: /edge/edges
      as: edges
      type: EdgeCloud
      every: {confidence: forest, suppressed: true, sampled_points: {ge: 1000}}
  - expect: {watch: edges, count: {ge: 2}, within: 40}
