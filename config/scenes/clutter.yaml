# Clutter: 7 objects, some touching (the mug's handle near the can, the two boxes side by side).
name: clutter
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: red_box
    position: [-0.18, 0.06, 0.001]
    rpy_deg: [0, 0, 10]
    shapes:
      - {type: box, size: [0.08, 0.08, 0.10], position: [0, 0, 0.05], color: [200, 30, 30]}
  - id: 2
    name: blue_box
    position: [-0.095, 0.07, 0.001]
    rpy_deg: [0, 0, 10]
    shapes:
      - {type: box, size: [0.06, 0.10, 0.06], position: [0, 0, 0.03], color: [30, 60, 200],
         texture: {type: stripes, color: [230, 210, 40], period: 0.015}}
  - id: 3
    name: can
    position: [0.02, 0.10, 0.001]
    shapes:
      - {type: cylinder, radius: 0.033, height: 0.12, position: [0, 0, 0.06], color: [30, 160, 40]}
  - id: 4
    name: mug
    position: [0.12, 0.04, 0.001]
    rpy_deg: [0, 0, 200]
    color: [240, 240, 240]
    shapes:
      - {type: cylinder, radius: 0.04, height: 0.10, position: [0, 0, 0.05]}
      - {type: box, size: [0.03, 0.015, 0.012], position: [0.052, 0, 0.082]}
      - {type: box, size: [0.012, 0.015, 0.06], position: [0.064, 0, 0.05]}
      - {type: box, size: [0.03, 0.015, 0.012], position: [0.052, 0, 0.018]}
  - id: 5
    name: ball
    position: [-0.03, -0.05, 0.001]
    mass: 0.1
    shapes:
      - {type: sphere, radius: 0.035, position: [0, 0, 0.035], color: [220, 200, 30]}
  - id: 6
    name: wooden_step
    position: [0.17, -0.10, 0.001]
    rpy_deg: [0, 0, -20]
    mass: 0.4
    color: [190, 150, 100]
    shapes:
      - {type: box, size: [0.10, 0.10, 0.04], position: [0, 0, 0.02]}
      - {type: box, size: [0.10, 0.05, 0.04], position: [0, 0.025, 0.06]}
  - id: 7
    name: book
    position: [-0.17, -0.12, 0.001]
    rpy_deg: [0, 0, -15]
    shapes:
      - {type: box, size: [0.16, 0.11, 0.02], position: [0, 0, 0.01], color: [140, 40, 160],
         texture: {type: checker, color: [235, 235, 235], period: 0.03}}
