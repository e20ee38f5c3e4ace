# 20 kB payloads at 200 Hz (4 MB/s), for filling a file quickly.
scenario: big_ticks
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 200, payload_bytes: 20000}
    outputs: {out: /it/big}
