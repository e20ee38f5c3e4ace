# A malformed model file fails the SecLearner with the file and line in its error; the player and the
# extractor go on: every recording still becomes an event chain.
name: sec_bad_model_file
timeout: 60
steps:
  - launch: {scenario: scenarios/sec_bad_model_file.yaml, cwd: "${source_dir}"}
  - watch: {topic: /secbad/raw, as: raw, type: SecMatrix, sequence: recording}
  - wait:
      component: learner
      state: failed
      where: {last_error: {contains: "tests/data/bad_sec_models.txt:"}}
      timeout: 30
  - expect: {watch: raw, count: {ge: 6}, within: 20, no_duplicates: true}
