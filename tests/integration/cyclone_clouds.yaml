# Issue 25: VGA clouds both ways between smx and a Cyclone DDS program (tests/cyclone/). The
# Cyclone program takes the simulator's PointCloud and its LabeledPointCloud ground truth and
# writes each unchanged on a topic of its own (Cyclone's decoding and encoding, with Cyclone's
# fragmentation); smx records both sides and they must be equal byte for byte, header included,
# paired by header.seq. Then it publishes a real Kinect cloud read from a PCD file into a running
# LccpSegmenter, which answers each with labels carrying its stamp and the very points and colours sent.
name: cyclone_clouds
timeout: 180
steps:
  - launch: {scenario: scenarios/cyclone_clouds.yaml, cwd: "${source_dir}"}
  - wait: {component: simulator, state: connected}
  - wait: {component: segmenter, state: initialized}
  - record:
      output: "${tmp}/echo.mcap"
      topics: [/camera/points, /cyclone/points, /camera/ground_truth, /cyclone/ground_truth]
      name: rec
  - watch: {topic: /cyclone/labels, type: LabeledPointCloud, as: answers}
  # --readers 2: smx record and the segmenter
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", echo, --domain, "${domain}", --type, PointCloud,
                --in, /camera/points, --out, /cyclone/points, --count, "3", --readers, "2", --timeout, "50"]
      stdout: {contains: "3 of 3 PointCloud 640x480 from /camera/points (source simulator"}
      timeout: 60
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", echo, --domain, "${domain}", --type,
                LabeledPointCloud, --in, /camera/ground_truth, --out, /cyclone/ground_truth, --count, "3",
                --readers, "1", --timeout, "50"]
      stdout: {contains: "3 of 3 LabeledPointCloud 640x480 from /camera/ground_truth (source simulator"}
      timeout: 60
  - stop: {name: rec, expect_exit: 0}
  - compare: {a: "${tmp}/echo.mcap", b: "${tmp}/echo.mcap", topic: /camera/points, topic_b: /cyclone/points,
              key: header.seq, bytes: true, min_matched: 3}
  - compare: {a: "${tmp}/echo.mcap", b: "${tmp}/echo.mcap", topic: /camera/ground_truth,
              topic_b: /cyclone/ground_truth, key: header.seq, bytes: true, min_matched: 3}
  # The segmenter answered the clouds the Cyclone program wrote.
  - expect: {watch: answers, count: {ge: 3}, within: 30}
  - run:
      command: ["${build_dir}/bin/smx_cyclone_client", publish-pcd, --domain, "${domain}",
                --pcd, "${source_dir}/data/pcl/milk_cartoon_all_small_clorox.pcd", --topic, /cyclone/points,
                --answers, /cyclone/labels, --count, "2", --timeout, "40"]
      stdout: {contains: "2 of 2 clouds answered with labels"}
      timeout: 90
