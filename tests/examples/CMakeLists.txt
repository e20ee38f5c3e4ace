# Tests of the example components (Ticker, Relay, Sink) in an in-process host.
add_executable(smx_examples_tests examples_tests.cpp)
target_link_libraries(smx_examples_tests PRIVATE smx_framework smx_catch_main)
target_compile_definitions(smx_examples_tests PRIVATE SMX_EXAMPLES_PLUGIN="$<TARGET_FILE:smx_examples_component>")
add_dependencies(smx_examples_tests smx_examples_component)
smx_warnings(smx_examples_tests)
catch_discover_tests(smx_examples_tests TEST_PREFIX "examples: ")
