# Ticker -> Relay -> Sink, relay and sink sharing one process.
scenario: ticker_relay
domain: 3
components:
  - name: ticker
    type: Ticker
    properties:
      rate_hz: 100
    outputs:
      out: /examples/ticks
  - name: relay
    type: Relay
    process: middle
    inputs: {in: /examples/ticks}
    outputs: {out: /examples/relayed}
    restart: on-failure
  - name: sink
    type: Sink
    process: middle
    inputs:
      in: /examples/relayed
    properties: {expect_count: 50}
    restart: always
