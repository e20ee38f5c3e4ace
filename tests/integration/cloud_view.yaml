# Output::loan and Input::onView (issue 10) on the zero-copy path: a relay takes the simulator's
# 30 Hz VGA clouds as views and republishes them from loans (both in shared memory); a check reads the
# relayed clouds as views and the simulator's as copies, and finds the same clouds. A view callback
# slower than the writer's 3 kept samples is detected, counted and logged once. A plain DDS reader
# joining the relay's topic gets the clouds serialized (copied from the loans) while the views go on.
name: cloud_view
timeout: 120
steps:
  - launch:
      scenario: scenarios/cloud_view_check.yaml
      name: zc
      cwd: ${source_dir}
      env: {SMX_PLUGIN_PATH: "${build_dir}/test_plugins", SMX_ZERO_COPY: "on"}
  - wait: {components: all, state: connected, timeout: 30}
  - wait: {component: check, where: {metrics.compared: {ge: 30}, metrics.views_zero_copy: {ge: 30}, ports.view.zero_copy: {ge: 30}}, timeout: 30}
  - wait: {component: relay, where: {metrics.loans_zero_copy: {ge: 30}, ports.in.zero_copy: {ge: 30}, ports.out.zero_copy: {ge: 30}}, timeout: 5}
  - wait: {component: check, where: {metrics.mismatches: 0, ports.view.invalid: 0, ports.copy.invalid: 0, ports.view.drops: {le: 30}}, timeout: 5}
  # Loans let go unpublished go back to the writer: with 5 dropped before each relayed cloud (more
  # than its 3 samples), the relayed ones still come from shared memory.
  - set: {component: relay, properties: {discard: 5}}
  - wait: {component: relay, where: {metrics.loans_zero_copy: {ge: 90}}, timeout: 10}
  - wait: {component: check, where: {metrics.compared: {ge: 90}, metrics.mismatches: 0, metrics.views_zero_copy: {ge: 90}}, timeout: 10}
  - set: {component: relay, properties: {discard: 0}}
  # 0.3 s a cloud, 9 frames: the writer reuses the sample the callback still reads.
  - set: {component: check, properties: {work_s: 0.3}}
  - wait: {component: check, where: {"ports.view.invalid_kinds.overwritten while read": {ge: 3}}, timeout: 20}
  - run: {command: [grep, -c, "\\[check\\] input 'view'.*overwritten by its writer while the onView callback read it", "${tmp}/zc.log"], stdout: {matches: "^1\\s*$"}}
  - set: {component: check, properties: {work_s: 0}}
  - watch: {topic: /relay/points, type: PointCloud, as: relayed, writers: 1, every: {width: 640, height: 480}}
  - expect: {watch: relayed, count: {ge: 10}, within: 10}
  - wait: {component: check, where: {metrics.compared: {ge: 200}, metrics.mismatches: 0}, timeout: 30}
