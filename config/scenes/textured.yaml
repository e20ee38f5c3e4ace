# Textured objects on a striped (wood-grain-like) table: the push paper's objects were mostly
# textured (Schiebener et al., section V-B), so colour helps the ICP match and the change detection.
name: textured
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70], texture: {type: stripes, color: [135, 98, 60], period: 0.03}}
objects:
  - id: 1
    name: cereal_box
    position: [-0.08, 0.02, 0.001]
    rpy_deg: [0, 0, 15]
    mass: 0.3
    shapes:
      - {type: box, size: [0.12, 0.06, 0.16], position: [0, 0, 0.08], color: [210, 40, 30],
         texture: {type: checker, color: [240, 220, 60], period: 0.03}}
  - id: 2
    name: striped_can
    position: [0.10, 0.0, 0.001]
    mass: 0.25
    shapes:
      - {type: cylinder, radius: 0.035, height: 0.11, position: [0, 0, 0.055], color: [30, 60, 200],
         texture: {type: stripes, color: [240, 240, 240], period: 0.015}}
