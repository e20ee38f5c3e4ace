# Its include is relative to this file's directory.
include: part_sink.yaml
components:
  - name: relay
    type: Relay
    inputs: {in: /part/ticks}
    outputs: {out: /part/relayed}
