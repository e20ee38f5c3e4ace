# The main scenario spread over two machines (agents "a" and "b"): the sensor side and the
# perception side. `smx run` asks each host's `smx agent` to start its process groups.
scenario: main_two_hosts
include: ../../../scenarios/lccp_push_verification.yaml
hosts:
  a: [simulator, segmenter]
  b: [verifier, evaluator]
