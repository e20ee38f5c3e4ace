# smx_eval push-verification end to end on one scene and one seed, and its bad-argument exits.
if(TARGET smx_eval)
  add_test(NAME "eval: one scene one seed"
    COMMAND smx_eval push-verification --seeds 1 --scenes ${PROJECT_SOURCE_DIR}/config/scenes/two_boxes.yaml
            --out ${CMAKE_BINARY_DIR}/eval_test)
  set_tests_properties("eval: one scene one seed" PROPERTIES PASS_REGULAR_EXPRESSION "mean WOv" TIMEOUT 60)

  add_test(NAME "eval: bad arguments exit 2"
    COMMAND ${CMAKE_COMMAND} -DSMX_EVAL=$<TARGET_FILE:smx_eval> -DWORK_DIR=${CMAKE_BINARY_DIR}/eval_test_bad
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/bad_arguments.cmake)
  set_tests_properties("eval: bad arguments exit 2" PROPERTIES TIMEOUT 30)
endif()

# smx_eval visual-collision, small: one trial per row, a short false-alarm run, one colliding grasp.
if(TARGET smx_eval)
  add_test(NAME "eval: visual collision, one trial each"
    COMMAND smx_eval visual-collision --trials 1 --false-alarm-frames 4 --correction-grasps 1
            --scenes ${PROJECT_SOURCE_DIR}/config/scenes/grasping/can.yaml --out ${CMAKE_BINARY_DIR}/eval_test_vc)
  set_tests_properties("eval: visual collision, one trial each" PROPERTIES
    PASS_REGULAR_EXPRESSION "Table II.*False alarms.*Fig. 5.*combined" TIMEOUT 120)
endif()

# smx_eval sec-learning, small: the whole chain (generator, extraction, de-noising, similarity,
# learner, classifier) over the 120 samples with 4 orders, at noise level 1 and again at 2 (doubled); it reports
# every section and the two levels side by side.
if(TARGET smx_eval)
  add_test(NAME "eval: sec learning, 4 orders, and again with the noise doubled"
    COMMAND smx_eval sec-learning --orders 4 --out ${CMAKE_BINARY_DIR}/eval_test_sec)
  set_tests_properties("eval: sec learning, 4 orders, and again with the noise doubled" PROPERTIES
    PASS_REGULAR_EXPRESSION "One pass.*4 independent orders.*validation.*testing.*pouring.*Noise doubled \\(level 2 against 1.*validation: precision / recall +[0-9.]+ / [0-9.]+ +[0-9.]+ / [0-9.]+"
    TIMEOUT 60)
endif()

# smx_eval ecsad-edges, small: two CAD-like shapes and one table top for training, one test cloud per
# source, without the FPFH and SHOT forests; every source and method in the table, the timing block.
if(TARGET smx_eval)
  add_test(NAME "eval: ecsad edges, small, without the FPFH and SHOT baselines"
    COMMAND smx_eval ecsad-edges --train-cad 2 --train-views 1 --test-clouds 1 --no-baselines
            --out ${CMAKE_BINARY_DIR}/eval_test_ecsad)
  set_tests_properties("eval: ecsad edges, small, without the FPFH and SHOT baselines" PROPERTIES
    PASS_REGULAR_EXPRESSION "ECSAD forest: [0-9]+ edge.*cad-like +stereo-like +kinect-like.*ECSAD forest +[0-9.]+ \\(.*multi-scale curvature +[0-9.]+.*timing over [0-9]+ test points"
    TIMEOUT 120)
endif()

# smx_eval ecsad-pose, small: four simulated scenes (two assemblies, an L and a T block), the edge
# variants only (section 6.2, the table removed, no early stop); the occlusion table, the totals, the
# timing lines and the per-kind table; and the test scene writer.
if(TARGET smx_eval)
  add_test(NAME "eval: ecsad pose, four simulated scenes, edges only"
    COMMAND smx_eval ecsad-pose --scenes 4 --milk-scenes 0 --no-surface --out ${CMAKE_BINARY_DIR}/eval_test_ecsad_pose)
  set_tests_properties("eval: ecsad pose, four simulated scenes, edges only" PROPERTIES
    PASS_REGULAR_EXPRESSION "occlusion +scenes +edges \\(section 6.2\\) +edges, table removed +edges, table rem., no stop.*[0-9]+-[0-9]+ % +[1-4] +[0-4]/[1-4] \\(.*all +4 +[0-4]/4 .*edges \\(section 6.2\\) +median +[0-9]+ ms, max +[0-9]+ ms.*edges, table removed +median +[0-9]+ ms.*per object kind.*assembly +2 +[0-2]/2 +[0-2]/2 +[0-2]/2"
    TIMEOUT 120)
  add_test(NAME "eval: ecsad pose writes the integration test's box scene"
    COMMAND smx_eval ecsad-pose --write-test-scene ${CMAKE_BINARY_DIR}/eval_test_box_scene)
  set_tests_properties("eval: ecsad pose writes the integration test's box scene" PROPERTIES
    PASS_REGULAR_EXPRESSION "box_model.pcd: [0-9]+ points; .*box_scene.pcd: [0-9]+ points, the model's centroid at" TIMEOUT 30)
endif()

# smx_eval multiview, small: four objects, two poses a lighting, one seed; the cue table, top-4 and the
# learning curve's rows for one to three views.
if(TARGET smx_eval)
  add_test(NAME "eval: multiview, four objects, small"
    COMMAND smx_eval multiview --objects 4 --samples 2 --seeds 1 --out ${CMAKE_BINARY_DIR}/eval_test_multiview)
  set_tests_properties("eval: multiview, four objects, small" PROPERTIES
    PASS_REGULAR_EXPRESSION "cue +calibrated +not calibrated.*shape +[0-9.]+ \\+- [0-9.]+ +[0-9.]+.*colour +[0-9.]+.*combined +[0-9.]+.*top-4 accuracy [0-9.]+.*views +1 +2 +3\n +1 +[0-9.]+ +[0-9.]+ +[0-9.]+\n +2 .*\n +3 .*report.json"
    TIMEOUT 120)
endif()

# smx_eval lccp-osd on the three mOSD scenes of data/osd/: Table I through the components (PCL's and
# the organized supervoxels side by side, the same WOv within 0.005), a coarse Fig. 4 sweep.
if(TARGET smx_eval)
  add_test(NAME "eval: lccp-osd on data/osd, P1, both implementations, beta every 90 deg"
    COMMAND smx_eval lccp-osd ${PROJECT_SOURCE_DIR}/data/osd --presets P1 --beta-step 90
            --out ${CMAKE_BINARY_DIR}/eval_test_lccp_osd)
  set_tests_properties("eval: lccp-osd on data/osd, P1, both implementations, beta every 90 deg" PROPERTIES
    PASS_REGULAR_EXPRESSION "Table I, objects ground truth.*boxes +1 .*stacked boxes +1 .*cylindric +1 .*all +3 .*Table I, parts.*P1 organized +[0-9.]+ ms: [0-9.]+x (faster|slower); WOv \\(objects\\) within 0\\.00[0-4][0-9] of pcl on 3 scenes.*P1 +90 .*Fig. 4: .*report: "
    FAIL_REGULAR_EXPRESSION "runs with problems"
    TIMEOUT 300)
endif()
