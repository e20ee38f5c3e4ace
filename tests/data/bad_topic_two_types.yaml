# CloudSink exists only in the unit tests' catalog: its input is a PointCloud.
scenario: topic_two_types
components:
  - name: ticker
    type: Ticker
    outputs: {out: /shared}
  - name: cloud
    type: CloudSink
    properties: {frame: map}
    inputs: {in: /shared}
