# Faults during the main scenario (issue 9): a component that throws in every callback is failed
# with its message, one whose callback blocks past its deadline is reported stalled and recovers,
# one stuck for good stays stalled and its host still stops; malformed samples of every input type
# of the flow are counted by kind, logged once, dropped, and the valid ones still flow.
name: faults_main_scenario
timeout: 150
steps:
  - launch:
      scenario: scenarios/main_with_faults.yaml
      name: faults
      processes: [segmenter, verifier, evaluator, ticker]
      cwd: ${source_dir}
      env: {SMX_PLUGIN_PATH: "${build_dir}/test_plugins"}
      set: ["evaluator.output_dir=${tmp}/eval_out"]
  - watch: {topic: /perception/lccp/segments, type: SegmentGraph, as: segments, writers: 1}
  - watch: {topic: /robot/push, type: PushCommand, as: pushes, writers: 1}
  - watch: {topic: /perception/push/verified, type: VerifiedObject, as: verified, where: {verified: true}, writers: 1}
  - launch:
      scenario: scenarios/main_with_faults.yaml
      name: simulator
      processes: [simulator]
      cwd: ${source_dir}
      env: {SMX_PLUGIN_PATH: "${build_dir}/test_plugins"}
  - wait: {components: [simulator, segmenter, verifier, evaluator, ticker], state: connected, timeout: 40}
  - wait: {component: thrower, state: failed, where: {last_error: {contains: "thrown in the input callback"}}, timeout: 20}
  - wait: {component: blocker, state: stalled, where: {last_error: {contains: "input callback has been running for"}}, timeout: 20}
  - wait: {component: stuck, state: stalled, where: {last_error: {contains: "over its deadline of 1 s"}}, timeout: 20}
  # The segmenter shares its process with the thrower and the blocker, the verifier with the stuck
  # one: the flow goes on beside them.
  - expect: {watch: segments, count: {ge: 1}, within: 30}
  - expect: {watch: pushes, count: {ge: 3}, within: 60}
  - expect: {watch: verified, count: {ge: 1}, within: 30}
  - wait: {component: verifier, where: {metrics.done: "true", metrics.pushes: {ge: 3}}, timeout: 10}
  - run: {command: [test, -s, "${tmp}/eval_out/report.json"]}
  - wait: {component: blocker, state: connected, where: {metrics.received: {ge: 21}}, timeout: 20}
  # Malformed samples, each into a topic the flow reads, three of each kind.
  - publish:
      topic: /camera/points
      type: PointCloud
      data: {width: 640, height: 480, xyz: [0.1, 0.2, 0.3], rgb: [1, 2, 3]}
      count: 3
  - publish:
      topic: /camera/points
      type: PointCloud
      data: {width: 2, height: 1, xyz: [0.1, 0.2, .inf, 0, 0, 1], rgb: [1, 2, 3, 4, 5, 6]}
      count: 3
  - publish:
      topic: /perception/lccp/labels
      type: LabeledPointCloud
      data: {width: 2, height: 1, xyz: [0, 0, 1, 0, 0, 1], rgb: [0, 0, 0, 0, 0, 0], labels: [1]}
      count: 3
  - publish: {topic: /robot/push, type: PushCommand, data: {distance: .nan, speed: 0.05}, count: 3}
  - publish: {topic: /robot/push_result, type: PushResult, data: {success: true, distance_moved: -.inf}, count: 3}
  - publish: {topic: /perception/push/verified, type: VerifiedObject, data: {verified: true, confidence: 7.5}, count: 3}
  # Counted per input and kind.
  - wait: {component: segmenter, where: {ports.cloud.invalid: 6, ports.cloud.invalid_kinds.xyz size: 3, ports.cloud.invalid_kinds.infinite xyz: 3}, timeout: 10}
  - wait: {component: verifier, where: {ports.cloud.invalid: 6, ports.labels.invalid: 3, ports.push_result.invalid: 3}, timeout: 10}
  - wait: {component: evaluator, where: {ports.labels.invalid: 3, ports.verified.invalid: 3, ports.verified.invalid_kinds.confidence range: 3}, timeout: 10}
  - wait: {component: simulator, where: {ports.push.invalid_kinds.non-finite distance: 3}, timeout: 10}
  # Logged once per kind and port.
  - run: {command: [grep, -c, "\\[segmenter\\] input 'cloud' .*xyz size: xyz holds 3 entries", "${tmp}/faults.log"], stdout: {matches: "^1\\s*$"}}
  - run: {command: [grep, -c, "\\[segmenter\\] input 'cloud' .*infinite xyz: point 0 has z = inf", "${tmp}/faults.log"], stdout: {matches: "^1\\s*$"}}
  - run: {command: [grep, -c, "\\[simulator\\] input 'push' .*non-finite distance: distance = nan", "${tmp}/simulator.log"], stdout: {matches: "^1\\s*$"}}
  # A valid push after them: the simulator pushes, renders, and the segmenter segments the new cloud.
  - watch: {topic: /perception/lccp/segments, type: SegmentGraph, as: after, writers: 1}
  - publish:
      topic: /robot/push
      type: PushCommand
      data: {target_id: 1, contact_point: {x: 0.0, y: 0.0, z: 0.05}, direction: {x: 1, y: 0, z: 0}, distance: 0.05, speed: 0.05}
  - expect: {watch: after, count: {ge: 1}, within: 20}
  # The stuck callback cannot be interrupted: its host leaves it behind and exits; the run ends.
  - stop: {name: faults, timeout: 20}
  - run: {command: [grep, -c, "left behind at exit: stuck (input callback running for", "${tmp}/faults.log"], stdout: {matches: "^1\\s*$"}}
