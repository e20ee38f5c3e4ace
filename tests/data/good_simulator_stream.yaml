# One TabletopSimulator streaming its cloud at 5 Hz (for smx view and smx topic tests).
scenario: simulator_stream
components:
  - name: simulator
    type: TabletopSimulator
    properties:
      scene: random
      seed: 3
      rate_hz: 5
    outputs:
      cloud: /camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
