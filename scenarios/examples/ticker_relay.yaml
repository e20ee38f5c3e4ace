# Ticker -> Relay -> Sink in three processes (the default: one process per component).
#   smx run scenarios/examples/ticker_relay.yaml
#   smx topic hz /examples/relayed          # from another terminal
scenario: ticker_relay
components:
  - name: ticker
    type: Ticker
    properties:
      rate_hz: 100
      payload_bytes: 64
    outputs:
      out: /examples/ticks
  - name: relay
    type: Relay
    restart: on-failure
    inputs:
      in: /examples/ticks
    outputs:
      out: /examples/relayed
  - name: sink
    type: Sink
    inputs:
      in: /examples/relayed
