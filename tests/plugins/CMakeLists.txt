# Components that exist only for the tests; built outside the default plugin path.
set(SMX_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins CACHE INTERNAL "")
smx_plugin(smx_test_components SOURCES test_components.cpp OUTPUT_DIR ${SMX_TEST_PLUGIN_DIR})
