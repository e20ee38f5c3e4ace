# The framework's tests: its parts on plain data and through in-process participants.
file(GLOB SMX_FRAMEWORK_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_framework_tests ${SMX_FRAMEWORK_TESTS})
target_link_libraries(smx_framework_tests PRIVATE smx_framework yaml-cpp smx_catch_main)
target_include_directories(smx_framework_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)  # seqlock.h
target_compile_definitions(smx_framework_tests PRIVATE SMX_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
  SMX_PLUGIN_BUILD_DIR="${SMX_PLUGIN_DIR}")
add_dependencies(smx_framework_tests smx_examples_component)
smx_warnings(smx_framework_tests)
catch_discover_tests(smx_framework_tests TEST_PREFIX "framework: ")

