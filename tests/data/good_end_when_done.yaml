# Ends by itself once the ticker has sent its 200 messages (smx run drains the flow, then stops).
scenario: ticker_relay_ends
end_when_done: ticker
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 100, count: 200}
    outputs: {out: /examples/ticks}
  - name: relay
    type: Relay
    inputs: {in: /examples/ticks}
    outputs: {out: /examples/relayed}
  - name: sink
    type: Sink
    inputs: {in: /examples/relayed}
    properties: {expect_count: 200}
