# A component that throws in onConnect shares a process with a sink that must keep running.
scenario: thrower
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 100}
    outputs: {out: /it/ticks}
  - name: thrower
    type: Thrower
    process: shared
    properties: {fail_in: connect}
    inputs: {in: /it/ticks}
    outputs: {out: /it/thrown}
  - name: sink
    type: Sink
    process: shared
    inputs: {in: /it/ticks}
