scenario: bad_deadline
components:
  - name: relay
    type: Relay
    deadline: -1
