# Bounded input queues (issue 9): behind a 30 Hz VGA cloud stream a consumer that takes 1 s a cloud
# drops the oldest clouds and counts them, and what it gets is recent: its queue holds 5 clouds
# (24 MiB; latency ~0.2 s), not the 32 of its reader profile's depth (which would be ~1.1 s old).
name: slow_consumer_bounded
timeout: 90
steps:
  - launch:
      scenario: scenarios/slow_cloud_consumer.yaml
      cwd: ${source_dir}
      env: {SMX_PLUGIN_PATH: "${build_dir}/test_plugins"}
  - wait: {components: all, state: connected, timeout: 30}
  - wait: {component: consumer, where: {metrics.received: {ge: 8}, ports.in.drops: {ge: 100}}, timeout: 30}
  - wait: {component: consumer, where: {ports.in.latency_ms: {le: 600}, ports.in.rate_hz: {le: 2}}, timeout: 10}
