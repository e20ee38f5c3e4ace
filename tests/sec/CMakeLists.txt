# Unit tests for smx_sec on plain data, hand-worked chains in the tests' comments. Every *.cpp here;
# pairing_tests.cpp runs the SecClassifier plugin in an in-process host.
file(GLOB SMX_SEC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_sec_tests ${SMX_SEC_TESTS})
target_link_libraries(smx_sec_tests PRIVATE smx_sec smx_framework smx_catch_main)
target_compile_definitions(smx_sec_tests PRIVATE SMX_SEC_PLUGIN="$<TARGET_FILE:smx_sec_component>")
add_dependencies(smx_sec_tests smx_sec_component)
smx_warnings(smx_sec_tests)
catch_discover_tests(smx_sec_tests TEST_PREFIX "sec: ")
