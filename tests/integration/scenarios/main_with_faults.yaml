# The main scenario with faulty components inside its processes (types from build/test_plugins):
# a Thrower that throws in every input callback and a Blocker whose callback blocks 4 s share the
# segmenter's process; a Blocker stuck for an hour shares the verifier's. Each is reported (failed,
# stalled) and the main flow goes on.
scenario: main_with_faults
include: ../../../scenarios/lccp_push_verification.yaml
components:
  - name: ticker
    type: Ticker
    properties: {rate_hz: 20}
    outputs: {out: /faults/ticks}
  - name: thrower
    type: Thrower
    process: segmenter
    properties: {fail_in: callback}
    inputs: {in: /faults/ticks}
    outputs: {out: /faults/thrown}
  - name: blocker
    type: Blocker
    process: segmenter
    deadline: 1
    properties: {block_on: 20, block_s: 4}
    inputs: {in: /faults/ticks}
    outputs: {out: /faults/blocked}
  - name: stuck
    type: Blocker
    process: verifier
    deadline: 1
    properties: {block_on: 3}
    inputs: {in: /faults/ticks}
    outputs: {out: /faults/stuck}
