# A consumer that needs a second per cloud behind the simulator's 30 Hz VGA stream (4.6 MB a cloud):
# its input queue keeps what fits in 24 MiB (5 clouds), not the 32 of its reader profile.
scenario: slow_cloud_consumer
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/two_boxes.yaml, seed: 1, rate_hz: 30}
    outputs: {cloud: /camera/points, ground_truth: /camera/ground_truth, hand: /robot/hand, push_result: /robot/push_result}
  - name: consumer
    type: SlowCloudSink
    properties: {work_s: 1.0}
    inputs: {in: /camera/points}
    deadline: 0
