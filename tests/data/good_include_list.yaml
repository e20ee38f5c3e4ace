# Includes after the components, as a list, one of them in a subdirectory.
scenario: include_list
components:
  - name: first
    type: Sink
    inputs: {in: /part/ticks}
include:
  - part_source.yaml
  - include/part_relay.yaml
