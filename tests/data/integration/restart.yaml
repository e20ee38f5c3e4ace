# The relay's host is restarted when it dies.
scenario: restart
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 100}
    outputs: {out: /it/ticks}
  - name: relay
    type: Relay
    restart: on-failure
    inputs: {in: /it/ticks}
    outputs: {out: /it/relayed}
  - name: sink
    type: Sink
    inputs: {in: /it/relayed}
