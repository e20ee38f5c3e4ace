# Included by other files: no scenario name needed.
components:
  - name: source
    type: Ticker
    properties: {rate_hz: 0.5}
    outputs: {out: /part/ticks}
