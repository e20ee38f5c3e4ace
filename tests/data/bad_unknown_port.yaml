scenario: unknown_port
components:
  - name: relay
    type: Relay
    inputs:
      input: /examples/ticks
