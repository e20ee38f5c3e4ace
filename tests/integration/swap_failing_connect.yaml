# A hot swap to a build whose onConnect throws is refused and leaves the old instance running:
# the relay keeps relaying every tick (no gap, no repeat), with its old build and no swap counted.
name: swap_failing_connect
timeout: 60
steps:
  - launch: {scenario: ../../scenarios/examples/ticker_relay.yaml}
  - wait: {components: all, state: connected}
  - watch: {topic: /examples/relayed, as: relayed, writers: 1}
  - expect: {watch: relayed, count: {ge: 20}, within: 5}
  - swap:
      component: relay
      library: "${build_dir}/test_plugins/libsmx_swap_test_components.so"
      expect: error
      message: {contains: onConnect}
  - expect: {watch: relayed, count: {ge: 150}, within: 5, no_loss: true, no_duplicates: true, max_gap: 0.2}
  - wait: {component: relay, state: connected, where: {swaps: 0, build_id: {contains: libsmx_examples_component}}, timeout: 5}
