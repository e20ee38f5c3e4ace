# Clouds between smx and a Cyclone DDS program (tests/integration/cyclone_clouds.yaml): the
# simulator streams its VGA cloud and ground truth at 2 Hz; a second LCCP segments what the Cyclone
# program writes on /cyclone/points and answers on /cyclone/labels. Scene paths are relative to the
# repository root (the script launches it there).
scenario: cyclone_clouds
components:
  - name: simulator
    type: TabletopSimulator
    properties:
      scene: config/scenes/two_boxes.yaml
      seed: 1
      rate_hz: 2
    outputs:
      cloud: /camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
  - name: segmenter
    type: LccpSegmenter
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /cyclone/points}
    outputs:
      labels: /cyclone/labels
      segments: /cyclone/segments
