# An EdgeDetector whose forest file is not a forest (tests/data/bad_sec_models.txt), beside the
# simulator and a curvature EdgeDetector in their own processes (tests/integration/edge_bad_model_file.yaml).
scenario: edge_bad_model_file
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/two_boxes.yaml, seed: 1, rate_hz: 1.0}
    outputs:
      cloud: /edgebad/points
      ground_truth: /edgebad/ground_truth
      hand: /edgebad/pusher
      push_result: /edgebad/push_result
      scene_graph: /edgebad/graphs
  - name: forest
    type: EdgeDetector
    properties: {confidence: forest, model_file: tests/data/bad_sec_models.txt}
    inputs: {cloud: /edgebad/points}
    outputs: {edges: /edgebad/forest_edges}
  - name: curvature
    type: EdgeDetector
    properties: {confidence: curvature}
    inputs: {cloud: /edgebad/points}
    outputs: {edges: /edgebad/edges}
