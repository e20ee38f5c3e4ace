scenario: good_faults
components:
  - name: relay
    type: Relay
    deadline: 0.5
    qos: {in: smx_reader_sensor, out: smx_writer_deep}
