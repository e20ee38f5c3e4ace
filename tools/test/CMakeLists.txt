# smx_test: `smx test <script.yaml>` execs this binary (PCL for PCD files and the message codec
# stay out of `smx`).
if(TARGET smx_msg_yaml AND TARGET smx_idl_text)
  add_executable(smx_test main.cpp script.cpp context.cpp watch.cpp report.cpp steps_process.cpp steps_flow.cpp
    steps_control.cpp steps_compare.cpp)
  find_package(PCL REQUIRED COMPONENTS common io)
  target_link_libraries(smx_test PRIVATE smx_framework smx_msg_yaml smx_idl_text smx_perception smx_mcap pcl_io
    CLI11::CLI11 yaml-cpp)
  target_compile_definitions(smx_test PRIVATE SMX_BUILD_DIR="${CMAKE_BINARY_DIR}" SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  smx_warnings(smx_test)
  add_dependencies(smx_test smx)
else()
  message(STATUS "smx_test: waiting for the smx_msg_yaml and smx_idl_text libraries (tools/msgyaml)")
endif()
