# Grasp scene 'cup' (issue 5, visual collision detection; Schiebener, Vahrenkamp, Asfour, section V):
# one graspable textured object (id 1) on a checkered table, a distractor (id 2) elsewhere in view, a
# textured wall behind the table and a floor around it (backdrop), so that the head camera's ego-motion
# gives optical flow everywhere. Grasps: palm poses in the object's frame (hand frame, hand.h: x the
# approach, y thumb -> fingers), one that succeeds and five whose thumb or a finger hits the object first
# (its axis about 1 cm from the object's centre, so the object is pushed away, not into the hand).
name: grasp_cup
table: {size: [1.8, 0.9, 0.04], color: [150, 110, 70], texture: {type: checker, color: [120, 85, 55], period: 0.04}}
backdrop:
  - {type: box, size: [3.0, 0.02, 1.6], position: [0, 0.5, 0.05], color: [200, 190, 160],
     texture: {type: checker, color: [90, 100, 120], period: 0.05}}
  - {type: box, size: [3.0, 3.0, 0.02], position: [0, 0, -0.76], color: [110, 110, 100],
     texture: {type: checker, color: [70, 70, 65], period: 0.1}}
objects:
  - id: 1
    name: cup
    position: [0.05, -0.02, 0.001]
    rpy_deg: [0, 0, 0]
    mass: 0.1
    friction: 0.5
    color: [240, 240, 240]
    texture: {type: checker, color: [60, 90, 200], period: 0.015}
    shapes:
      - {type: cylinder, radius: 0.03, height: 0.09, position: [0, 0, 0.045]}
  - id: 2
    name: distractor
    position: [-0.28, 0.18, 0.001]
    rpy_deg: [0, 0, 30]
    mass: 0.2
    color: [40, 120, 200]
    texture: {type: checker, color: [250, 250, 250], period: 0.02}
    shapes:
      - {type: box, size: [0.06, 0.05, 0.08], position: [0, 0, 0.04]}
grasps:                     # object frame; pre-grasp 0.1 m back along the approach, 0.05 m/s
  - {name: centred, object: 1, position: [0.045, -0.0, 0.05], rpy_deg: [0, 0, 180], expect: success}
  - {name: finger_hits, object: 1, position: [0.045, 0.04, 0.05], rpy_deg: [0, 0, 180], expect: collision}
  - {name: thumb_hits, object: 1, position: [0.045, -0.04, 0.05], rpy_deg: [0, 0, 180], expect: collision}
  - {name: turned_finger_hits, object: 1, position: [0.026, 0.0507, 0.05], rpy_deg: [0, 0, 205], expect: collision}
  - {name: turned_thumb_hits, object: 1, position: [0.026, -0.0507, 0.05], rpy_deg: [0, 0, 155], expect: collision}
  - {name: slightly_turned_thumb_hits, object: 1, position: [0.0382, -0.0423, 0.05], rpy_deg: [0, 0, 170], expect: collision}
