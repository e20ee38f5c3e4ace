# One box in the middle of the table. Table top at z = 0; objects' frames at their footprint centre.
name: one_box
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70], friction: 0.5}
objects:
  - id: 1
    name: red_box
    position: [0.0, 0.0, 0.001]
    rpy_deg: [0, 0, 20]
    mass: 0.3
    friction: 0.5
    shapes:
      - {type: box, size: [0.10, 0.08, 0.08], position: [0, 0, 0.04], color: [200, 30, 30]}
