# smx_grasp on plain data: the corrective offsets of the four strategies and the retreat.
add_executable(smx_grasp_tests main.cpp correction_tests.cpp executor_tests.cpp)
target_link_libraries(smx_grasp_tests PRIVATE smx_grasp Catch2::Catch2)
smx_warnings(smx_grasp_tests)
catch_discover_tests(smx_grasp_tests TEST_PREFIX "grasp: ")
