# The included components come first, at the point of the include.
scenario: with_include
include: part_source.yaml
components:
  - name: sink
    type: Sink
    inputs: {in: /part/ticks}
