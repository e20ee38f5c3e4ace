# A dynamic property changed at run time (as `smx component set` does) takes effect on the next
# message: LCCP's concavity tolerance from 10 to 0 degrees splits the two boxes of a 320x240
# cloud into more segments (9 -> 11 measured), from the first cloud segmented after the reply on.
# An out-of-range value is refused with the property's name and changes nothing.
name: property_change
timeout: 60
steps:
  - launch:
      scenario: scenarios/stream_lccp.yaml
      cwd: "${source_dir}"
      set: [simulator.width=320, simulator.height=240, simulator.fx=262.5, simulator.fy=262.5,
            simulator.cx=159.5, simulator.cy=119.5, simulator.rate_hz=5]
  - wait: {components: all, state: connected}
  - expect: {topic: /perception/lccp/segments, count: {ge: 2}, every: {segments.size: {le: 10}}, within: 5}
  - set: {component: segmenter, properties: {concavity_tolerance_deg: 500}, expect: error,
          message: {contains: concavity_tolerance_deg}}
  - set: {component: segmenter, properties: {concavity_tolerance_deg: 0}}
  - expect: {topic: /perception/lccp/segments, count: {ge: 3}, every: {segments.size: {ge: 11}}, within: 5}
  - wait: {component: segmenter, where: {properties.concavity_tolerance_deg: 0}, state: connected, timeout: 5}
