# The deliverable's main data flow (its Fig. 1.1, dashed arrow): a simulated table top is
# segmented by LCCP; the verifier pushes a segment, and what moved verifies, corrects and
# extends it; the evaluator scores both against the simulator's ground truth. A host that crashes
# is started again (restart: on-failure); the flow picks up where the restarted one rejoins. The run
# ends by itself once the verifier is done and the evaluator has scored what it sent (--keep-running:
# it runs on until Ctrl-C).
#   smx run scenarios/lccp_push_verification.yaml
scenario: lccp_push_verification
end_when_done: verifier
components:
  - name: simulator
    restart: on-failure
    type: TabletopSimulator
    properties:
      scene: config/scenes/two_boxes.yaml
      seed: 1
    inputs: {push: /robot/push}
    outputs:
      cloud: /camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
  - name: segmenter
    restart: on-failure
    type: LccpSegmenter
    properties:
      preset: P1
      remove_ground_plane: true
    inputs: {cloud: /camera/points}
    outputs:
      labels: /perception/lccp/labels
      segments: /perception/lccp/segments
  - name: verifier
    restart: on-failure
    type: PushVerifier
    inputs:
      cloud: /camera/points
      labels: /perception/lccp/labels
      push_result: /robot/push_result
    outputs:
      push: /robot/push
      hypotheses: /perception/push/hypotheses
      verified: /perception/push/verified
  - name: evaluator
    restart: on-failure
    type: SegmentationEvaluator
    properties:
      output_dir: eval_out
    inputs:
      ground_truth: /camera/ground_truth
      labels: /perception/lccp/labels
      verified: /perception/push/verified
