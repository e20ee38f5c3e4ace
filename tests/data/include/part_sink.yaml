components:
  - name: relayed_sink
    type: Sink
    inputs: {in: /part/relayed}
