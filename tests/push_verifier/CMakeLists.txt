add_executable(smx_push_tests test_change_detection.cpp test_push_planning.cpp test_motion.cpp test_session.cpp)
target_link_libraries(smx_push_tests PRIVATE smx_push_verifier smx_catch_main)
smx_warnings(smx_push_tests)
catch_discover_tests(smx_push_tests TEST_PREFIX "push: ")
