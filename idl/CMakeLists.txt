smx_idl_library(smx_msg
  IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}
  SUPPORT support/summary.cpp support/validate.cpp support/registry.cpp)
target_include_directories(smx_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_msg PRIVATE fmt::fmt)
set_source_files_properties(support/summary.cpp support/validate.cpp support/registry.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Werror")
# The per-point checks of clouds (firstInfinite) vectorized: -O2 of g++ 12 does not.
set_source_files_properties(support/validate.cpp PROPERTIES COMPILE_OPTIONS "-Wall;-Wextra;-Werror;-O3")

# ROS 2's messages as ROS 2 puts them on DDS (idl/ros2/), for the Ros2Bridge component.
smx_idl_plain_library(smx_ros2_msg IDL_DIR ${CMAKE_CURRENT_SOURCE_DIR}/ros2 GEN_DIR ros2)

# The generated sources in batches (cmake/SmxTargets.cmake): they share the Fast DDS headers.
smx_unity_build(smx_msg smx_ros2_msg)
