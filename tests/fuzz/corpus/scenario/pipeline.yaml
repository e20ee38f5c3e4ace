scenario: fuzz_seed
domain: 7
components:
  - name: camera
    type: Source
    process: sensors
    restart: on-failure
    deadline: 2.5
    properties: {rate_hz: 30, count: 10, verbose: true, name: kinect, mode: exact, weights: [0.5, 1], ids: [3, 4], tags: [x, y]}
    outputs: {cloud: /camera/points}
  - name: sink
    type: Sink
    properties:
      frame: base
      threshold: 0.25
    inputs: {in: /camera/points, extra: /extra}
    outputs: {out: /out}
#set sink.threshold=0.75
