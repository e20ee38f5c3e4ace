# Visual collision detection during grasping with corrective reactions (the deliverable's section
# 2.3; Schiebener, Vahrenkamp, Asfour): the simulated head camera watches the hand approach; the
# detector looks for an object moving in front of the hand; the executor retreats, corrects the
# grasp pose by its strategy and approaches again. The hand comes from the HandTracker (III-A) fed
# with the simulator's noisy forward kinematics; /head/hand is the simulator's true pose, to compare.
#   smx run scenarios/visual_collision_grasping.yaml
#   smx topic echo /grasp/outcome                      # from another terminal, then request a grasp:
#   (tests/integration/visual_collision_grasp.yaml publishes one that collides)
scenario: visual_collision_grasping
components:
  - name: simulator
    type: TabletopSimulator
    properties:
      scene: config/scenes/grasping/can.yaml
      seed: 1
    inputs: {grasp: /robot/grasp, object_motion: /robot/object_motion}
    outputs:
      cloud: /camera/points
      ground_truth: /camera/ground_truth
      hand: /robot/hand
      push_result: /robot/push_result
      image: /head/image
      hand_camera: /head/hand
      grasp_outcome: /robot/grasp_outcome
      hand_fk: /head/hand_fk
      # The object localization of the paper's visual servoing (Fig. 3), from the ground truth.
      object: /robot/object
      object_camera: /head/object
  # III-A: the hand tracked in the head camera's images from the noisy forward kinematics.
  - name: tracker
    type: HandTracker
    inputs: {image: /head/image, hand_fk: /head/hand_fk}
    outputs: {hand: /head/hand_tracked}
  - name: detector
    type: CollisionDetector
    # The region in front of the hand has the object's size (III-C, footnote 3): the can is 12 cm
    # tall; 1.25 of it, so that it still holds the can after it moved.
    properties: {region_size: 0.15}
    # The fingertip of a collision: the one nearest the localized object (IV-A).
    inputs: {image: /head/image, hand: /head/hand_tracked, object: /head/object}
    outputs: {collision: /perception/collision}
  - name: executor
    type: GraspExecutor
    properties: {strategy: rotation, max_corrections: 4}
    inputs:
      request: /grasp/request
      collision: /perception/collision
      hand: /robot/hand
      object: /robot/object
      motion_result: /robot/grasp_outcome
    outputs:
      motion: /robot/grasp
      correction: /grasp/correction
      outcome: /grasp/outcome
