# Output::loan and Input::onView (issue 10) without the zero-copy path: loans are samples of the
# port's type, views point into deserialized samples; the relayed clouds, read as views, are the
# simulator's, read as copies.
name: cloud_view_serialized
timeout: 60
steps:
  - launch:
      scenario: scenarios/cloud_view_check.yaml
      cwd: ${source_dir}
      env: {SMX_PLUGIN_PATH: "${build_dir}/test_plugins", SMX_ZERO_COPY: "off"}
  - wait: {components: all, state: connected, timeout: 30}
  - wait: {component: check, where: {metrics.compared: {ge: 30}, metrics.views: {ge: 30}, ports.view.zero_copy: 0}, timeout: 30}
  - wait: {component: relay, where: {metrics.relayed: {ge: 30}, metrics.loans_zero_copy: 0, ports.out.zero_copy: 0}, timeout: 5}
  - wait: {component: check, where: {metrics.mismatches: 0, metrics.views_zero_copy: 0, ports.view.invalid: 0}, timeout: 5}
