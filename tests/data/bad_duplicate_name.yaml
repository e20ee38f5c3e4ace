scenario: duplicate_name
include: part_source.yaml
components:
  - name: ticker
    type: Ticker
  - name: source
    type: Ticker
