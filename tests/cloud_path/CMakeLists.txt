# The main flow's clouds by view (issue 28 item 5): the copies a cloud takes from the simulator's
# renderer to the verifier's analysis, counted (smx::cloudCopies) in the four plugins of
# scenarios/lccp_push_verification.yaml, each in its own in-process host (participant) over real DDS.
add_executable(smx_cloud_path_tests main.cpp test_cloud_copies.cpp)
target_link_libraries(smx_cloud_path_tests PRIVATE smx_framework Catch2::Catch2)
target_compile_definitions(smx_cloud_path_tests PRIVATE
  SMX_SCENES_DIR="${PROJECT_SOURCE_DIR}/config/scenes"
  SMX_SIMULATOR_PLUGIN="$<TARGET_FILE:smx_simulator_component>"
  SMX_LCCP_PLUGIN="$<TARGET_FILE:smx_lccp_component>"
  SMX_PUSH_VERIFIER_PLUGIN="$<TARGET_FILE:smx_push_verifier_component>"
  SMX_EVALUATOR_PLUGIN="$<TARGET_FILE:smx_evaluator_component>")
add_dependencies(smx_cloud_path_tests smx_simulator_component smx_lccp_component smx_push_verifier_component
  smx_evaluator_component)
smx_warnings(smx_cloud_path_tests)
catch_discover_tests(smx_cloud_path_tests TEST_PREFIX "cloud path: ")
