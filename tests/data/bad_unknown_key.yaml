scenario: unknown_key
components:
  - name: ticker
    type: Ticker
    propertes: {rate_hz: 5}
