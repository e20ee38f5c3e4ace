# CloudSink exists only in the unit tests' catalog; its `frame` property has no default.
scenario: missing_required
components:
  - name: ticker
    type: Ticker
  - name: cloud
    type: CloudSink
