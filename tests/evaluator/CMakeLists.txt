# Tests for smx_evaluator (measures on hand-made label arrays, report and pictures) and for the
# SegmentationEvaluator plugin in an in-process host.
add_executable(smx_evaluator_tests measures_tests.cpp report_tests.cpp plugin_tests.cpp osd_tests.cpp)
target_link_libraries(smx_evaluator_tests PRIVATE smx_evaluator smx_framework opencv_imgcodecs smx_catch_main)
target_compile_definitions(smx_evaluator_tests PRIVATE SMX_EVALUATOR_PLUGIN="$<TARGET_FILE:smx_evaluator_component>")
add_dependencies(smx_evaluator_tests smx_evaluator_component)
smx_warnings(smx_evaluator_tests)
catch_discover_tests(smx_evaluator_tests TEST_PREFIX "evaluator: ")
