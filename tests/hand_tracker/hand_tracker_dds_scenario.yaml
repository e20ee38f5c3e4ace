# The HandTracker over DDS (tests/hand_tracker/hand_tracker_dds.yaml runs it): the simulator's head camera
# image and noisy forward kinematics (hand_fk) into the tracker; the simulator's ground truth (hand_camera)
# beside it for `smx topic echo`. Paths relative to the source directory.
scenario: hand_tracker_dds
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/grasping/can.yaml, seed: 1}
    inputs: {grasp: /ht/grasp}
    outputs: {image: /ht/image, hand_camera: /ht/hand_truth, hand_fk: /ht/hand_fk, grasp_outcome: /ht/outcome}
  - name: tracker
    type: HandTracker
    inputs: {image: /ht/image, hand_fk: /ht/hand_fk}
    outputs: {hand: /ht/hand}
