# end_when_done: the run ends by itself once the ticker has sent its 300 messages. The relay takes
# 10 ms a message, so it is still 2-3 s behind when the ticker is done: smx run lets it drain (the
# sink gets all 300) before it stops the hosts.
scenario: chain_ends
end_when_done: ticker
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 1000, payload_bytes: 64, count: 300, wait_for_subscribers: 1}
    outputs: {out: /it/ticks}
  - name: relay
    type: Relay
    properties: {wait_for_subscribers: 1, work_ms: 10}
    inputs: {in: /it/ticks}
    outputs: {out: /it/relayed}
  - name: sink
    type: Sink
    properties: {expect_count: 300}
    inputs: {in: /it/relayed}
