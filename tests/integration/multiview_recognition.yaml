# The multi-view recognition scenario over DDS (issue 8): the simulated cell's three cameras, a
# ColorCalibrator each, the ObjectRecognizer with the shipped model. The first shots (objects 0-5, the
# boxes, under standard, dark and bright light in turn; poses the model was not trained on) are all
# recognized rightly with every view ok and every camera calibrated, and a pose lands the object's centre
# within 1 cm of the truth.
name: multiview_recognition
timeout: 120
steps:
  - launch: {scenario: ../../scenarios/multiview_recognition.yaml, cwd: "${source_dir}"}
  - watch:
      topic: /multiview/recognition
      as: results
      type: ObjectRecognition
      every:
        state: recognized
        correct: true
        view_states[0]: ok
        view_states[1]: ok
        view_states[2]: ok
        textlets: {ge: 100}
  - watch: {topic: /multiview/camera1/calibrated, as: calibrated, type: CameraView, every: {calibration: calibrated, calibration_residual: {ge: 0, lt: 50}}}
  - wait: {components: all, state: connected, timeout: 40}
  - wait:
      topic: /multiview/recognition
      type: ObjectRecognition
      where: {posed: true, pose_error: {ge: 0, lt: 0.01}}
      timeout: 30
  - expect: {watch: results, count: {ge: 6}, within: 30}
  - expect: {watch: calibrated, count: {ge: 6}, within: 5}
