scenario: bad_qos_port
components:
  - name: relay
    type: Relay
    qos:
      input: smx_reader_sensor
