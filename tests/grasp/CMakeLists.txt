# smx_grasp on plain data: the corrective offsets of the four strategies and the retreat; the
# GraspExecutor plugin in an in-process host pairing collisions and motion ends with their hand poses.
add_executable(smx_grasp_tests correction_tests.cpp executor_tests.cpp pairing_tests.cpp)
target_link_libraries(smx_grasp_tests PRIVATE smx_grasp smx_framework smx_catch_main)
target_compile_definitions(smx_grasp_tests PRIVATE SMX_GRASP_PLUGIN="$<TARGET_FILE:smx_grasp_component>")
add_dependencies(smx_grasp_tests smx_grasp_component)
smx_warnings(smx_grasp_tests)
catch_discover_tests(smx_grasp_tests TEST_PREFIX "grasp: ")
