# One of each primitive: a box, a standing cylinder, a sphere, a lying cylinder.
name: primitives
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: box
    position: [-0.15, 0.0, 0.001]
    shapes:
      - {type: box, size: [0.07, 0.07, 0.07], position: [0, 0, 0.035], color: [200, 30, 30]}
  - id: 2
    name: can
    position: [0.0, 0.05, 0.001]
    shapes:
      - {type: cylinder, radius: 0.033, height: 0.12, position: [0, 0, 0.06], color: [30, 160, 40],
         texture: {type: stripes, color: [240, 240, 240], period: 0.012}}
  - id: 3
    name: ball
    position: [0.12, -0.05, 0.001]
    mass: 0.1
    friction: 0.8
    shapes:
      - {type: sphere, radius: 0.035, position: [0, 0, 0.035], color: [220, 200, 30]}
  - id: 4
    name: lying_can
    position: [0.0, -0.12, 0.001]
    rpy_deg: [0, 0, 70]
    shapes:
      - {type: cylinder, radius: 0.03, height: 0.10, position: [0, 0, 0.03], rpy_deg: [90, 0, 0], color: [30, 60, 200]}
