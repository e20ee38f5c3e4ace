# The simulator streaming a small (160x120) cloud at 30 Hz into LCCP, for the swap, property,
# replay and restart scripts of smx test (the segmenter's host is restarted when it dies).
# Intrinsics are the VGA ones scaled by 1/4. Scene paths are relative to the repository root
# (the scripts launch it there: `cwd: ${source_dir}`).
scenario: stream_lccp
components:
  - name: simulator
    type: TabletopSimulator
    properties:
      scene: config/scenes/two_boxes.yaml
      seed: 1
      width: 160
      height: 120
      fx: 131.25
      fy: 131.25
      cx: 79.5
      cy: 59.5
      rate_hz: 30
    outputs:
      cloud: /camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
  - name: segmenter
    type: LccpSegmenter
    restart: on-failure
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
