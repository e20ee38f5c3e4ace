# Real labeled scenes through LCCP, each scored against its ground truth as in the LCCP paper's
# Table I: data/osd/ holds three scenes of the modified Object Segmentation Database (mOSD, its
# README there; the whole set: `smx eval lccp-osd DIR`). The provider sends a scene once the segmenter
# has answered the one before (pace); the run ends by itself after the last scene, once the flow has
# drained, with eval_out/osd/report.json (objects and parts measures per scene, stage times).
#   smx run scenarios/lccp_osd.yaml
scenario: lccp_osd
end_when_done: dataset
components:
  - name: dataset
    type: PcdProvider
    properties:
      path: data/osd
      rate_hz: 50
      loop: false
      frame_id_from_file: true
      wait_for_subscribers: 1
      wait_for_ground_truth_subscribers: 1
    inputs: {pace: /perception/lccp/labels}
    outputs: {cloud: /camera/points, ground_truth: /camera/ground_truth}
  - name: segmenter
    type: LccpSegmenter
    properties: {preset: P1}
    inputs: {cloud: /camera/points}
    outputs: {labels: /perception/lccp/labels, segments: /perception/lccp/segments}
  - name: evaluator
    type: SegmentationEvaluator
    properties: {output_dir: eval_out/osd, ground_truth_labels: osd, pictures_per_frame: true}
    inputs:
      ground_truth: /camera/ground_truth
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
