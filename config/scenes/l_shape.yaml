# The LCCP paper's wooden-cube "L" (Stein et al. 2014, Fig. 1): two boxes of one rigid body, an L
# in top view with its concave inner corner at the back, so the camera (at -y) sees only flat
# fronts and convex edges: LCCP should keep it as 1 segment.
name: l_shape
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: wooden_l
    position: [0.0, 0.0, 0.001]
    mass: 0.4
    friction: 0.6
    color: [190, 150, 100]
    shapes:
      - {type: box, size: [0.16, 0.06, 0.06], position: [0, 0, 0.03]}      # front bar along x
      - {type: box, size: [0.06, 0.10, 0.06], position: [0.05, 0.08, 0.03]} # back leg at +x
