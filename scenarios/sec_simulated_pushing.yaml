# Semantic Event Chains on a simulated scene (issue 6, item 1): each push in the TabletopSimulator is
# one recording of ground-truth scene graphs (Bullet's contacts between the objects and the pusher,
# the table excluded); the SecExtractor makes its event chain, raw and de-noised, and the SecLearner
# learns models from them as from the generated demonstrations.
#   smx run scenarios/sec_simulated_pushing.yaml
#   smx topic echo /simsec/raw                  # from another terminal, then push (as
#   (tests/integration/sec_simulated_push.yaml does: the first box into the second)
scenario: sec_simulated_pushing
components:
  - name: simulator
    type: TabletopSimulator
    properties: {scene: config/scenes/boxes_in_row.yaml, seed: 1}
    inputs: {push: /simsec/push}
    outputs:
      cloud: /simsec/points
      ground_truth: /simsec/ground_truth
      hand: /simsec/pusher
      push_result: /simsec/push_result
      scene_graph: /simsec/graphs
  - name: extractor
    type: SecExtractor
    inputs: {graphs: /simsec/graphs}
    outputs: {raw: /simsec/raw, denoised: /simsec/chains}
  - name: learner
    type: SecLearner
    inputs: {chains: /simsec/chains}
    outputs: {labels: /simsec/labels, models: /simsec/models}
