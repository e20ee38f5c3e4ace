scenario: out_of_range
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: -5}
