scenario: bad
components:
  - name: camera
    type: Source
    properties: {rate_hz: -3, mode: slow, ids: [a], weights: x}
    outputs: {cloud: /camera/points, nope: /x}
  - name: camera
    type: Unknown
    deadline: forever
