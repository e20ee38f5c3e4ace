# The simulator's 30 Hz VGA clouds read by one component twice: as copies (onMessage) straight from
# the simulator, and as views (onView) behind a relay that takes them as views and republishes them
# from loans (Output::loan). The check compares the two for each cloud.
scenario: cloud_view_check
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/two_boxes.yaml, seed: 1, rate_hz: 30}
    outputs: {cloud: /camera/points, ground_truth: /camera/ground_truth, hand: /robot/hand, push_result: /robot/push_result}
  - name: relay
    type: LoanRelay
    inputs: {in: /camera/points}
    outputs: {out: /relay/points}
  - name: check
    type: CloudViewCheck
    inputs: {view: /relay/points, copy: /camera/points}
    deadline: 0
