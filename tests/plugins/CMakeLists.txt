# Components that exist only for the tests; built outside the default plugin path.
set(SMX_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test_plugins CACHE INTERNAL "")
smx_plugin(smx_test_components SOURCES test_components.cpp OUTPUT_DIR ${SMX_TEST_PLUGIN_DIR})
# Builds of a Relay for hot-swap tests (smx swap ... --library): one that works, one whose onConnect throws.
smx_plugin(smx_swap_relay SOURCES swap_relay.cpp OUTPUT_DIR ${SMX_TEST_PLUGIN_DIR})
smx_plugin(smx_swap_test_components SOURCES swap_relay.cpp OUTPUT_DIR ${SMX_TEST_PLUGIN_DIR})
target_compile_definitions(smx_swap_test_components PRIVATE SMX_SWAP_FAIL_IN_CONNECT)
