# Nothing set: every property and port gets its default.
scenario: defaults
components:
  - name: ticker
    type: Ticker
  - name: sink
    type: Sink
