scenario: anchors
components:
  - &c {name: s, type: Source}
  - <<: *c
    name: t
