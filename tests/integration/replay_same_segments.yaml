# A recorded run replayed into LCCP gives the same segments: the simulator's clouds and LCCP's
# segments are recorded (smx record), then LCCP runs alone, the recorded clouds are published into
# it with their headers, and its new segments are recorded and compared with the first ones,
# cloud by cloud (cloud_seq is the cloud's header.seq, kept by the replay).
# Compared: every segment (label, points, supervoxels, centroid, bounding box), the adjacency
# edges, the ground points and the warning. (LCCP numbers segments by their first pixel; with
# PCL's own numbering one cloud segmented twice got permuted labels.)
name: replay_same_segments
timeout: 90
steps:
  - launch:
      scenario: scenarios/stream_lccp.yaml
      name: live
      cwd: "${source_dir}"
      set: [simulator.width=320, simulator.height=240, simulator.fx=262.5, simulator.fy=262.5,
            simulator.cx=159.5, simulator.cy=119.5, simulator.rate_hz=10]
  - wait: {components: all, state: connected}
  - record: {output: "${tmp}/live.mcap", topics: [/camera/points, /perception/lccp/segments], name: live_record}
  - expect: {topic: /perception/lccp/segments, count: {ge: 20}, within: 10}
  - stop: {name: live_record, expect_exit: 0}
  - stop: {name: live}
  - launch: {scenario: scenarios/stream_lccp.yaml, name: lccp_alone, processes: [segmenter], cwd: "${source_dir}"}
  - wait: {component: segmenter, state: initialized}
  - record: {output: "${tmp}/replayed.mcap", topics: [/perception/lccp/segments], name: replay_record}
  - watch: {topic: /perception/lccp/segments, type: SegmentGraph, as: replayed, sequence: cloud_seq, writers: 1}
  - publish: {mcap: "${tmp}/live.mcap", topics: [/camera/points]}
  # The live recording holds 19 or 20 clouds: smx record may join one cloud after the segments'
  # watch (a reader that sees the writer is not always seen by it yet; 19 in a fresh-clone CI run).
  - expect: {watch: replayed, count: {ge: 18}, within: 10, no_loss: true, no_duplicates: true}
  - stop: {name: replay_record, expect_exit: 0}
  - compare:
      a: "${tmp}/live.mcap"
      b: "${tmp}/replayed.mcap"
      topic: /perception/lccp/segments
      key: cloud_seq
      fields: [segments, edge_a, edge_b, ground_points, warning]
      min_matched: 15
