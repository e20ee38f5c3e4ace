find_package(Catch2 REQUIRED)
include(Catch)

# Unit tests: algorithms and framework parts on plain data.
file(GLOB SMX_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(smx_unit_tests ${SMX_UNIT_TESTS})
target_link_libraries(smx_unit_tests PRIVATE smx_framework yaml-cpp Catch2::Catch2)
target_compile_definitions(smx_unit_tests PRIVATE SMX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SMX_PLUGIN_BUILD_DIR="${SMX_PLUGIN_DIR}")
add_dependencies(smx_unit_tests smx_examples)
smx_warnings(smx_unit_tests)
catch_discover_tests(smx_unit_tests TEST_PREFIX "unit: ")

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/convert/CMakeLists.txt)
  add_subdirectory(convert)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plugins/CMakeLists.txt)
  add_subdirectory(plugins)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
