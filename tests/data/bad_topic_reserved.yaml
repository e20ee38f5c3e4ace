scenario: topic_reserved
components:
  - name: sink
    type: Sink
    inputs: {in: /smx/monitor}
