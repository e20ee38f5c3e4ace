# A mug: a cylinder with a handle of three boxes, one rigid body (solid: the inside is not modelled).
name: mug
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: mug
    position: [0.0, 0.0, 0.001]
    rpy_deg: [0, 0, -30]
    mass: 0.3
    color: [240, 240, 240]
    shapes:
      - {type: cylinder, radius: 0.04, height: 0.10, position: [0, 0, 0.05]}
      - {type: box, size: [0.03, 0.015, 0.012], position: [0.052, 0, 0.082]}  # handle, top
      - {type: box, size: [0.012, 0.015, 0.06], position: [0.064, 0, 0.05]}  # handle, side
      - {type: box, size: [0.03, 0.015, 0.012], position: [0.052, 0, 0.018]}  # handle, bottom
