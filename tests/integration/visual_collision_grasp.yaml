# Visual collision detection during grasping, end to end over DDS: the simulator's head camera
# watches the hand approach the can with a grasp whose finger hits it (grasp_can's finger_hits,
# in world coordinates); the CollisionDetector sees the can move in front of the hand, the
# GraspExecutor retreats, corrects the grasp pose (rotation strategy) and approaches again, and
# reports the grasp's outcome. Success rates are the evaluation's business, not this script's.
name: visual_collision_grasp
timeout: 120
steps:
  - launch: {scenario: ../../scenarios/visual_collision_grasping.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected, timeout: 30}
  - watch: {topic: /grasp/correction, as: corrections, writers: 1}
  - watch: {topic: /grasp/correction, as: first_correction, where: {attempt: 1}, every: {fingertip: {ge: 1}}}
  - watch: {topic: /perception/collision, as: events, writers: 1}
  - publish:
      topic: /grasp/request
      type: GraspCommand
      data:
        header: {frame_id: world}
        pregrasp: {position: {x: 0.148, y: 0.09, z: 0.061}, orientation: {z: 1, w: 0}}
        grasp: {position: {x: 0.048, y: 0.09, z: 0.061}, orientation: {z: 1, w: 0}}
        speed: 0.05
  - expect: {topic: /grasp/outcome, count: {ge: 1}, every: {corrections: {ge: 1}, collisions: {ge: 1}}, within: 90}
  - expect: {watch: corrections, count: {ge: 1}, within: 1}
  # The finger hit the can, not the thumb (index 0): the first correction names the fingertip nearest
  # the localized can (IV-A).
  - expect: {watch: first_correction, count: {eq: 1}, within: 1}
  - expect: {watch: events, count: {ge: 10}, within: 1}
