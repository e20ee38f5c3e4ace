# Multi-view object instance recognition (issue 8; the deliverable's section 2.6, Mustafa, Pugeault, Buch,
# Krueger): the simulated work cell shows one of its 40 catalogue objects a shot, under standard, dark and
# bright light in turn (shot n: object n mod 40, light n mod 3; poses from 100 on, unlike the training's), to three cameras about 120 deg apart; each camera's ColorCalibrator maps its colours
# by the 24-patch checker lying before it (section III-C); the ObjectRecognizer merges the three views'
# textlets, classifies their relation histograms with the forest the build trains
# (build/models/multiview_objects.yml.gz, on the standard and bright light: smx eval multiview
# --write-model) and poses the object from its nearest training instance (section V). The simulator's truth
# makes every result say whether it is right, and how far the posed object's centre is from the true one.
#   smx run scenarios/multiview_recognition.yaml
#   smx topic echo /multiview/recognition           # from another terminal: one ObjectRecognition a shot
#   smx topic echo /multiview/truth                 # what the simulator showed
scenario: multiview_recognition
components:
  - name: cell
    type: MultiViewSimulator
    properties: {rate_hz: 1.0, lighting: cycle}
    outputs: {camera0: /multiview/camera0/raw, camera1: /multiview/camera1/raw, camera2: /multiview/camera2/raw, truth: /multiview/truth}
  # The checkers' places are part of the work cell, measured once like the cameras' extrinsics:
  # [x, y, yaw_deg] on the table, world frame.
  - name: calibrate0
    type: ColorCalibrator
    process: calibration
    properties: {checker: [0.12, -0.19, -90]}
    inputs: {view: /multiview/camera0/raw}
    outputs: {calibrated: /multiview/camera0/calibrated}
  - name: calibrate1
    type: ColorCalibrator
    process: calibration
    properties: {checker: [0.0975, 0.2025, 32]}
    inputs: {view: /multiview/camera1/raw}
    outputs: {calibrated: /multiview/camera1/calibrated}
  - name: calibrate2
    type: ColorCalibrator
    process: calibration
    properties: {checker: [-0.2247, 0.0028, 147]}
    inputs: {view: /multiview/camera2/raw}
    outputs: {calibrated: /multiview/camera2/calibrated}
  - name: recognizer
    type: ObjectRecognizer
    inputs: {view0: /multiview/camera0/calibrated, view1: /multiview/camera1/calibrated, view2: /multiview/camera2/calibrated,
             truth: /multiview/truth}
    outputs: {recognition: /multiview/recognition}
