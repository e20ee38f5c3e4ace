find_package(Catch2 REQUIRED)
include(Catch)

# Every test program links smx_catch_main instead of Catch2::Catch2: Catch2's main compiled once (it was
# one main.cpp per folder, each about 3 s), and catch.hpp precompiled per program for its sources (about
# 0.3 s of a test file's 1.5-3.5 s; build time, issue 28).
add_library(smx_catch_main STATIC support/catch_main.cpp)
target_link_libraries(smx_catch_main PUBLIC Catch2::Catch2)
target_precompile_headers(smx_catch_main INTERFACE <catch2/catch.hpp>)

# No property default written outside its parameter struct, beyond what property_defaults_todo.txt
# still allows (issue 28; smx/params.h).
add_test(NAME "check: property defaults only in parameter structs"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_property_defaults.cmake)

# Every components/<name>/ in the one component shape (docs/architecture.md); and the check itself
# finds each kind of violation in a folder made to have them (tests/data/bad_shape).
add_test(NAME "check: every component folder has the component shape"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_component_shape.cmake)
add_test(NAME "check: the component-shape check lists every violation of a bad folder"
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/bad_shape -P ${CMAKE_CURRENT_SOURCE_DIR}/check_component_shape.cmake)
set_tests_properties("check: the component-shape check lists every violation of a bad folder" PROPERTIES
  PASS_REGULAR_EXPRESSION "components/foo: no README.md.*components/foo: no component.*its tests are not in tests/foo/.*components/foo/plugin: not part of the component shape.*include/smx/bar: the include directory is include/smx/foo/.*src/foo.cpp: '#include <smx/component.h>' belongs in component/.*'namespace smx::bar', the namespace is smx::foo.*registers a component outside component/.*library target 'smx_bar'.*plugin target 'smx_foo_plugin'")

# One folder per component's tests (tests/<component>/), the framework's (framework/), the perception
# layer's (perception/) and the kinds that span them (plugins/, integration/, ...), each with its CMakeLists.txt.
# plugins/ first: integration/ uses the directory it defines.
add_subdirectory(plugins)
file(GLOB children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  if(NOT child STREQUAL "plugins" AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()

# Every test program compiled in batches (smx_unity_build, cmake/SmxTargets.cmake): a test file's own
# code is small beside the headers it shares with the others.
foreach(child ${children})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${child}/CMakeLists.txt)
    continue()
  endif()
  get_property(programs DIRECTORY ${child} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t IN LISTS programs)
    get_target_property(kind ${t} TYPE)
    if(kind STREQUAL "EXECUTABLE")
      smx_unity_build(${t})
    endif()
  endforeach()
endforeach()
