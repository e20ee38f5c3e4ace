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
