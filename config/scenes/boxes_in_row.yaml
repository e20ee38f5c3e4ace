# Two boxes in a row along x, 2 cm apart: a push along +x on the first moves both.
name: boxes_in_row
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: first
    position: [-0.06, 0.0, 0.001]
    mass: 0.2
    shapes:
      - {type: box, size: [0.08, 0.08, 0.08], position: [0, 0, 0.04], color: [30, 160, 40]}
  - id: 2
    name: second
    position: [0.04, 0.0, 0.001]
    mass: 0.2
    shapes:
      - {type: box, size: [0.08, 0.08, 0.08], position: [0, 0, 0.04], color: [220, 200, 30]}
