# A simulator asked to localize an object its scene does not have, beside a ticker and a relay in
# other processes (one per component, the default; tests/integration/bad_localized_object.yaml).
scenario: bad_localized_object
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/grasping/can.yaml, localized_object: 7}
    outputs: {image: /bad/image, object: /bad/object}
  - name: ticker
    type: Ticker
    properties: {rate_hz: 50}
    outputs: {out: /bad/ticks}
  - name: relay
    type: Relay
    inputs: {in: /bad/ticks}
    outputs: {out: /bad/relayed}
