# The LCCP paper's wooden-cube "step" (Stein et al. 2014, Fig. 1): a low box with a second box on
# its back half; the concave edge between the low top and the high front faces the camera, so
# LCCP should split it into 2 segments (ground truth: one object).
name: step
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: wooden_step
    position: [0.0, 0.0, 0.001]
    mass: 0.4
    friction: 0.6
    color: [190, 150, 100]
    shapes:
      - {type: box, size: [0.12, 0.12, 0.05], position: [0, 0, 0.025]}        # low step
      - {type: box, size: [0.12, 0.06, 0.05], position: [0, 0.03, 0.075]}     # high step, back half
