# The multi-view work cell with every bad input the recognizer must report (tests/integration/
# multiview_bad_input.yaml): no checkers on the table, camera 2 publishing nothing, every second shot the
# bare table; and an ObjectRecognizer whose model file is no model.
scenario: multiview_faults
components:
  - name: cell
    type: MultiViewSimulator
    properties: {rate_hz: 2.0, objects: [4], checker: false, missing_camera: 2, empty_every: 2}
    outputs: {camera0: /mvfault/camera0/raw, camera1: /mvfault/camera1/raw, camera2: /mvfault/camera2/raw, truth: /mvfault/truth}
  - name: calibrate0
    type: ColorCalibrator
    process: calibration
    properties: {checker: [0.12, -0.19, -90]}
    inputs: {view: /mvfault/camera0/raw}
    outputs: {calibrated: /mvfault/camera0/calibrated}
  - name: calibrate1
    type: ColorCalibrator
    process: calibration
    properties: {checker: [0.0975, 0.2025, 32]}
    inputs: {view: /mvfault/camera1/raw}
    outputs: {calibrated: /mvfault/camera1/calibrated}
  - name: calibrate2
    type: ColorCalibrator
    process: calibration
    properties: {checker: [-0.2247, 0.0028, 147]}
    inputs: {view: /mvfault/camera2/raw}
    outputs: {calibrated: /mvfault/camera2/calibrated}
  - name: recognizer
    type: ObjectRecognizer
    properties: {view_timeout: 0.5}
    inputs: {view0: /mvfault/camera0/calibrated, view1: /mvfault/camera1/calibrated, view2: /mvfault/camera2/calibrated}
    outputs: {recognition: /mvfault/recognition}
  - name: bad
    type: ObjectRecognizer
    properties: {model_file: tests/data/bad_sec_models.txt}
    inputs: {view0: /mvfault/camera0/calibrated}
    outputs: {recognition: /mvfault/bad_recognition}
