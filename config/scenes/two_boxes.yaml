# Two boxes 25 cm apart.
name: two_boxes
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: red_box
    position: [-0.125, 0.0, 0.001]
    mass: 0.3
    shapes:
      - {type: box, size: [0.08, 0.08, 0.10], position: [0, 0, 0.05], color: [200, 30, 30]}
  - id: 2
    name: blue_box
    position: [0.125, 0.02, 0.001]
    rpy_deg: [0, 0, -25]
    mass: 0.3
    shapes:
      - {type: box, size: [0.12, 0.06, 0.06], position: [0, 0, 0.03], color: [30, 60, 200]}
