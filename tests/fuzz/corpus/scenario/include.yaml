scenario: with_include
include: [fuzz.yaml]
components:
  - {name: a, type: Source, restart: always}
  - {name: b, type: Sink, properties: {frame: f}, process: a}
