# Warnings on and fatal for project code (not for generated code).
function(smx_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Werror)
endfunction()

# smx_plugin(<name> SOURCES ... [LIBS ...]): a component plugin, a shared library in the plugin dir.
function(smx_plugin name)
  cmake_parse_arguments(P "" "OUTPUT_DIR" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${P_SOURCES})
  target_link_libraries(${name} PRIVATE smx_framework ${P_LIBS})
  smx_warnings(${name})
  if(NOT P_OUTPUT_DIR)
    set(P_OUTPUT_DIR ${SMX_PLUGIN_DIR})
  endif()
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR})
  target_compile_definitions(${name} PRIVATE SMX_PLUGIN_LIBRARY="${name}")
endfunction()
