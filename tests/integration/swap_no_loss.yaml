# LCCP hot-swapped three times (a new build of its library each time) while the simulator streams
# 160x120 clouds at 30 Hz (LCCP needs ~12 ms a cloud at that size): every cloud segmented once
# (cloud_seq, the input's header.seq, has no gap and no repeat), and no gap in the output longer
# than one frame period plus the new instance's start time (from the swap replies) plus two more
# periods for the scheduling jitter of a 2-core machine (gaps of 50 ms are seen without a swap, and
# 78 ms once with three builds running beside the tests); a swap that stalled the flow for a library
# reload or a reconnect would take longer.
name: swap_no_loss
timeout: 90
steps:
  - launch: {scenario: scenarios/stream_lccp.yaml, cwd: "${source_dir}"}
  - wait: {components: all, state: connected}
  - watch: {topic: /perception/lccp/segments, as: segments, sequence: cloud_seq, writers: 1}
  - expect: {watch: segments, count: {ge: 15}, within: 5}
  - swap: {component: segmenter, library: "${build_dir}/plugins/libsmx_lccp_component.so", as: swap1}
  - expect: {watch: segments, count: {ge: 45}, within: 5}
  - swap: {component: segmenter, library: "${build_dir}/plugins/libsmx_lccp_component.so", as: swap2}
  - expect: {watch: segments, count: {ge: 75}, within: 5}
  - swap: {component: segmenter, library: "${build_dir}/plugins/libsmx_lccp_component.so", as: swap3}
  - expect:
      watch: segments
      count: {ge: 105}
      within: 5
      no_loss: true
      no_duplicates: true
      max_gap: {le: 0.1, plus_ms: ["${swap1.start_ms}", "${swap2.start_ms}", "${swap3.start_ms}"]}
  - wait: {component: segmenter, state: connected, where: {swaps: 3}, timeout: 5}
