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

# smx_unity_build(<target>...): the target's sources compiled in batches of 8, one compiler run a
# batch (CMake's UNITY_BUILD), when SMX_UNITY_BUILD is on (the default; -DSMX_UNITY_BUILD=OFF for one
# file a run while iterating). A batch parses the heavy headers (Fast DDS, CLI11, PCL, Catch2) once:
# smx_msg's 39 generated sources take 10 s of CPU instead of 29 s, the smx tool's 22 sources 16 s
# instead of 88 s (issue 28, build time). Sources with their own COMPILE_OPTIONS stay on their own.
option(SMX_UNITY_BUILD "Compile the targets named by smx_unity_build in batches (unity build)" ON)
function(smx_unity_build)
  if(SMX_UNITY_BUILD)
    set_target_properties(${ARGN} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    # A class of one file with a member from that file's anonymous namespace is fine; g++ warns about
    # it once the file is included by the batch's source (-Wsubobject-linkage; C++ only: gcc calls the
    # option an error for C under -Werror, which ccache hides on a cache hit).
    foreach(t ${ARGN})
      target_compile_options(${t} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-Wno-subobject-linkage>)
    endforeach()
  endif()
endfunction()
