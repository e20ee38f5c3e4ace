# Unit tests for smx_simulator (plain data, no DDS), plus the plugin in an in-process host.
add_executable(smx_simulator_tests test_scene.cpp test_world.cpp test_renderer.cpp test_plugin.cpp test_grasp.cpp)
target_link_libraries(smx_simulator_tests PRIVATE smx_simulator smx_framework smx_catch_main)
target_compile_definitions(smx_simulator_tests PRIVATE SMX_SCENES_DIR="${PROJECT_SOURCE_DIR}/config/scenes"
  SMX_PLUGIN_BUILD_DIR="${SMX_PLUGIN_DIR}")
add_dependencies(smx_simulator_tests smx_simulator_component)
smx_warnings(smx_simulator_tests)
catch_discover_tests(smx_simulator_tests TEST_PREFIX "simulator: ")
