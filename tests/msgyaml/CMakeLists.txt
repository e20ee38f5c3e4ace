# smx_msg_yaml on every smx type against Fast DDS's own serialization, and on plain data.
add_executable(smx_msg_yaml_tests msg_yaml_tests.cpp)
target_link_libraries(smx_msg_yaml_tests PRIVATE smx_msg_yaml smx_msg smx_idl_text yaml-cpp fmt::fmt smx_catch_main)
smx_warnings(smx_msg_yaml_tests)
catch_discover_tests(smx_msg_yaml_tests TEST_PREFIX "msgyaml: ")
