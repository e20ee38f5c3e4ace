# A T of two boxes (one rigid body), lying flat, its bar at the back.
name: t_shape
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: t
    position: [0.0, 0.0, 0.001]
    rpy_deg: [0, 0, 15]
    mass: 0.3
    color: [30, 160, 170]
    shapes:
      - {type: box, size: [0.16, 0.05, 0.05], position: [0, 0.055, 0.025]}   # bar
      - {type: box, size: [0.05, 0.11, 0.05], position: [0, -0.025, 0.025]}  # stem
