# smx_mcap on plain data: files written and read back, byte layout against the specification, bad files.
add_executable(smx_mcap_tests mcap_tests.cpp)
target_link_libraries(smx_mcap_tests PRIVATE smx_mcap smx_catch_main)
smx_warnings(smx_mcap_tests)
catch_discover_tests(smx_mcap_tests TEST_PREFIX "mcap: ")
