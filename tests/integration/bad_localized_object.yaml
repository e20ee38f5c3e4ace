# A bad simulator property (localized_object: an id the scene does not have) fails that component
# with a message naming the property and the scene; the other components keep running.
name: bad_localized_object
timeout: 60
steps:
  - launch: {scenario: scenarios/bad_localized_object.yaml, cwd: "${source_dir}"}
  - wait:
      component: simulator
      state: failed
      where: {last_error: {contains: "property localized_object: scene 'grasp_can' has no object 7"}}
      timeout: 30
  - wait: {components: [ticker, relay], state: connected, timeout: 10}
  - watch: {topic: /bad/relayed, as: relayed, writers: 1}
  - expect: {watch: relayed, count: {ge: 20}, within: 5}
