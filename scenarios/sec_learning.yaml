# Semantic Event Chains (the deliverable's section 2.4; Aksoy, Tamosiunaite, Woergoetter): generated
# manipulation recordings as scene graphs -> event chains, raw and de-noised -> unsupervised
# learning of models, and a classifier that uses the models as they are learned.
#   smx run scenarios/sec_learning.yaml
#   smx topic echo /sec/labels                 # from another terminal: model, tau, models per sample
scenario: sec_learning
components:
  - name: player
    type: DemonstrationPlayer
    properties: {set: training, seed: 1}
    outputs: {graphs: /sec/graphs}
  - name: extractor
    type: SecExtractor
    inputs: {graphs: /sec/graphs}
    outputs: {raw: /sec/raw, denoised: /sec/chains}
  - name: learner
    type: SecLearner
    inputs: {chains: /sec/chains}
    outputs: {labels: /sec/labels, models: /sec/models}
  - name: classifier
    type: SecClassifier
    properties: {min_samples: 3}
    inputs: {chains: /sec/chains, models: /sec/models}
    outputs: {labels: /sec/classes}
