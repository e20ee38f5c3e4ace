# A full disk while recording (issue 9), as a 10 MB file size limit (prlimit): `smx record` stops
# cleanly, says why, and the file it leaves reads up to its last whole record (smx replay reads it).
# (Under the limit Fast DDS cannot make its 64 MB shared-memory segment and says so; UDP carries it.)
name: record_disk_full
timeout: 60
steps:
  - launch: {scenario: ../data/integration/big_ticks.yaml, name: ticks}
  - wait: {component: ticker, state: connected}
  - run:
      command: [prlimit, "--fsize=10000000", "${build_dir}/bin/smx", record, /it/big, -o, "${tmp}/full.mcap", --duration, "30", --domain, "${domain}"]
      expect_exit: 1
      stdout: {matches: "stopped: .*full.mcap: write failed at offset [0-9]+: File too large(.|\\n)*ends after the last record that was written whole: [1-9][0-9]+ messages readable"}
      timeout: 40
  - run: {command: [smx, replay, "${tmp}/full.mcap", --rate, "100", --domain, "${domain}"], stdout: {matches: "published [1-9][0-9]+ messages"}}
