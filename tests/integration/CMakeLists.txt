# Integration tests: real `smx run` / `smx host` processes over real Fast DDS.
find_package(nlohmann_json REQUIRED)
add_executable(smx_integration_tests process.cpp test_run.cpp test_cli.cpp test_monitor.cpp test_record.cpp test_swap.cpp test_script.cpp test_security.cpp test_hosts.cpp test_discovery_server.cpp test_dashboard.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(smx_integration_tests PRIVATE smx_framework smx_mcap smx_catch_main nlohmann_json::nlohmann_json
                                                    PkgConfig::HTTPLIB)
target_compile_definitions(smx_integration_tests PRIVATE
  SMX_BIN="$<TARGET_FILE:smx>"
  SMX_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  SMX_TEST_PLUGIN_DIR="${SMX_TEST_PLUGIN_DIR}"
  SMX_PLUGIN_BUILD_DIR="${SMX_PLUGIN_DIR}"
  SMX_SOURCE_SCENARIOS="${PROJECT_SOURCE_DIR}/scenarios"
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SMX_NODE_MODULES="${CMAKE_BINARY_DIR}/node/node_modules"
  SMX_MCAP_CHECK_JS="${PROJECT_SOURCE_DIR}/tests/mcap/check_with_mcap_core.js"
  SMX_FOXGLOVE_CHECK_JS="${PROJECT_SOURCE_DIR}/tests/mcap/check_foxglove.js"
  SMX_CPU_HOG_BIN="$<TARGET_FILE:smx_cpu_hog>"
  SMX_BADLINK_BIN="$<TARGET_FILE:smx_badlink>")
add_dependencies(smx_integration_tests smx smx_cpu_hog smx_badlink smx_view smx_examples_component smx_simulator_component smx_test_components smx_swap_relay smx_swap_test_components)
smx_warnings(smx_integration_tests)
catch_discover_tests(smx_integration_tests TEST_PREFIX "integration: " PROPERTIES RUN_SERIAL TRUE)
if(TARGET smx_test)
  add_dependencies(smx_integration_tests smx_test) # test_script.cpp runs `smx test`
endif()

# The smx test scripts (tests/integration/*.yaml), one ctest each; JUnit XML in test-results/.
file(GLOB smx_test_scripts CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
foreach(script ${smx_test_scripts})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME "script: ${name}"
    COMMAND $<TARGET_FILE:smx> test ${script} --junit ${CMAKE_BINARY_DIR}/test-results/${name}.xml)
  set_tests_properties("script: ${name}" PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
endforeach()
