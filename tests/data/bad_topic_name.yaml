scenario: topic_name
components:
  - name: ticker
    type: Ticker
    outputs:
      out: examples/ticks
