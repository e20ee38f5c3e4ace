scenario: unknown_property
components:
  - name: ticker
    type: Ticker
    properties:
      rate_hz: 10
      rate: 5
