# Unit tests for smx_sec on plain data, hand-worked chains in the tests' comments. Every *.cpp here.
file(GLOB SMX_SEC_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_sec_tests ${SMX_SEC_TESTS})
target_link_libraries(smx_sec_tests PRIVATE smx_sec Catch2::Catch2)
smx_warnings(smx_sec_tests)
catch_discover_tests(smx_sec_tests TEST_PREFIX "sec: ")
