# A forest file that is no forest fails that EdgeDetector with the property and the file in its error;
# the simulator and the curvature EdgeDetector go on.
name: edge_bad_model_file
timeout: 90
steps:
  - launch: {scenario: scenarios/edge_bad_model_file.yaml, cwd: "${source_dir}"}
  - watch: {topic: /edgebad/edges, as: edges, type: EdgeCloud, every: {confidence: curvature}}
  - wait:
      component: forest
      state: failed
      where: {last_error: {contains: "property model_file: tests/data/bad_sec_models.txt: not an OpenCV random forest"}}
      timeout: 30
  - expect: {watch: edges, count: {ge: 2}, within: 40}
