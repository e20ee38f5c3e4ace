scenario: unknown_type
components:
  - name: ticker
    type: Ticker
  - name: mystery
    type: Teleporter
