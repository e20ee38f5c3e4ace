scenario: wrong_type
components:
  - name: ticker
    type: Ticker
    properties:
      rate_hz: fast
