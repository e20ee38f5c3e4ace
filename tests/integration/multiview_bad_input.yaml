# Bad input to the multi-view recognition gives clear states, not a crash (issue 8): a view that does not
# come is "missing" (with the topic and the timeout), a bare table "no object" in every view, a view without
# a checker "no checker" (the calibrator saying why); a malformed view is counted and dropped at its
# calibrator's input (the framework's validation, kind "xyz size"); a model file that is no model fails that recognizer, naming the property and the file, while
# the others go on.
name: multiview_bad_input
timeout: 150
steps:
  - launch: {scenario: scenarios/multiview_faults.yaml, cwd: "${source_dir}"}
  - wait:
      component: bad
      state: failed
      where: {last_error: {contains: "property model_file: tests/data/bad_sec_models.txt: not a multi-view model (OpenCV: Input file is invalid)"}}
      timeout: 60
  - watch:
      topic: /mvfault/recognition
      as: results
      type: ObjectRecognition
      every:
        view_states[2]: missing
        view_messages[2]: {contains: "no view on /mvfault/camera2/calibrated within 0.5 s"}
        view_states[0]: {in: [no checker, no object]}
  - wait:
      topic: /mvfault/recognition
      type: ObjectRecognition
      where:
        state: no object
        view_states[0]: no object
        view_states[1]: no object
        message: {contains: "0 textlets from 3 views"}
      timeout: 40
  - wait:
      topic: /mvfault/recognition
      type: ObjectRecognition
      where:
        view_states[0]: no checker
        view_messages[0]: {contains: "not calibrated (no checker: the patches' grey levels do not follow"}
      timeout: 40
  - publish:
      topic: /mvfault/camera0/raw
      type: CameraView
      data: {camera: camera0, shot: 999, width: 4, height: 2, xyz: [0, 0, 1], rgb: [1, 2, 3]}
  - wait: {component: calibrate0, state: connected, where: {ports.view.invalid: 1, ports.view.invalid_kinds.xyz size: "1"}, timeout: 20}
  - expect: {watch: results, count: {ge: 4}, within: 40}
