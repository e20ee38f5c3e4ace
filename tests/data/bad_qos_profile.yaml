scenario: bad_qos
components:
  - name: relay
    type: Relay
    qos: {in: smx_writer}
