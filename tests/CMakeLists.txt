find_package(Catch2 REQUIRED)
include(Catch)

# Unit tests: algorithms and framework parts on plain data.
file(GLOB SMX_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
add_executable(smx_unit_tests ${SMX_UNIT_TESTS})
target_link_libraries(smx_unit_tests PRIVATE smx_framework yaml-cpp Catch2::Catch2)
target_include_directories(smx_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/framework/src)  # seqlock.h
target_compile_definitions(smx_unit_tests PRIVATE SMX_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SMX_PLUGIN_BUILD_DIR="${SMX_PLUGIN_DIR}")
add_dependencies(smx_unit_tests smx_examples)
smx_warnings(smx_unit_tests)
catch_discover_tests(smx_unit_tests TEST_PREFIX "unit: ")

# No property default written outside its parameter struct, beyond what property_defaults_todo.txt
# still allows (issue 28; smx/params.h).
add_test(NAME "check: property defaults only in parameter structs"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_property_defaults.cmake)

# One folder per module's tests (convert/, plugins/, integration/, ...), each with its CMakeLists.txt.
# plugins/ first: integration/ uses the directory it defines.
add_subdirectory(plugins)
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  if(NOT child STREQUAL "plugins" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
