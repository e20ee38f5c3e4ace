# A flat object (a book, 1.5 cm thick) next to a small box: hard to tell from the table.
name: flat_object
table: {size: [1.2, 0.8, 0.04], color: [150, 110, 70]}
objects:
  - id: 1
    name: book
    position: [-0.05, 0.0, 0.001]
    rpy_deg: [0, 0, 10]
    mass: 0.25
    friction: 0.6
    shapes:
      - {type: box, size: [0.20, 0.14, 0.015], position: [0, 0, 0.0075], color: [40, 90, 160]}
  - id: 2
    name: small_box
    position: [0.15, 0.05, 0.001]
    mass: 0.15
    shapes:
      - {type: box, size: [0.05, 0.05, 0.05], position: [0, 0, 0.025], color: [200, 90, 20]}
