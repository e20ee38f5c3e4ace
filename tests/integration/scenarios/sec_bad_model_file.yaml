# A SecLearner whose model file is malformed (tests/data/bad_sec_models.txt), beside the player and
# the extractor in their own processes (tests/integration/sec_bad_model_file.yaml).
scenario: sec_bad_model_file
components:
  - name: player
    type: DemonstrationPlayer
    properties: {recordings: 6, rate_hz: 100}  # 1-3 s a recording: the watch matches before the first chain
    outputs: {graphs: /secbad/graphs}
  - name: extractor
    type: SecExtractor
    inputs: {graphs: /secbad/graphs}
    outputs: {raw: /secbad/raw, denoised: /secbad/chains}
  - name: learner
    type: SecLearner
    properties: {model_file: tests/data/bad_sec_models.txt}
    inputs: {chains: /secbad/chains}
    outputs: {labels: /secbad/labels, models: /secbad/models}
