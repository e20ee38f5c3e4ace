# 3D edges with ECSAD (issue 7): the TabletopSimulator's Kinect-like cloud of two boxes, once a second;
# the EdgeDetector's forest (config/models/ecsad_edges.yml.gz, written by
#   build/bin/smx_eval ecsad-edges --write-model config/models/ecsad_edges.yml.gz)
# gives the edge confidences, thinned by non-maximum suppression.
#   smx run scenarios/edge_detection.yaml
#   smx topic echo /edge/edges                   # from another terminal: "cloud N: M edge points of K ..."
scenario: edge_detection
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/two_boxes.yaml, seed: 1, rate_hz: 1.0}
    outputs:
      cloud: /edge/points
      ground_truth: /edge/ground_truth
      hand: /edge/pusher
      push_result: /edge/push_result
      scene_graph: /edge/graphs
  - name: edges
    type: EdgeDetector
    properties: {confidence: forest}
    inputs: {cloud: /edge/points}
    outputs: {edges: /edge/edges}
