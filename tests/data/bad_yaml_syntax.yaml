scenario: yaml_syntax
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 10
  - name: sink
    type: Sink
