# 1000 messages at 100 Hz through three processes; nothing may be lost.
# The ticker and the relay wait for their readers, so no message goes out before the chain is up.
scenario: chain_1000
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 100, payload_bytes: 256, count: 1000, wait_for_subscribers: 1}
    outputs: {out: /it/ticks}
  - name: relay
    type: Relay
    properties: {wait_for_subscribers: 1}
    inputs: {in: /it/ticks}
    outputs: {out: /it/relayed}
  - name: sink
    type: Sink
    properties: {expect_count: 1000}
    inputs: {in: /it/relayed}
