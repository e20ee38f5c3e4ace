# smx_ros2_bridge: ROS 2's point cloud and image layouts on plain data (no DDS, no messages);
# smx_ros2_bridge_component: the Ros2Bridge plugin (smx ports on one side, a DDS participant with
# ROS 2's types from idl/ros2/ on the other).
add_library(smx_ros2_bridge SHARED src/point_cloud2.cpp src/ros_names.cpp)
target_include_directories(smx_ros2_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_ros2_bridge PRIVATE fmt::fmt)
smx_warnings(smx_ros2_bridge)

smx_plugin(smx_ros2_bridge_component SOURCES component/ros2_bridge.cpp component/ros2_input.cpp LIBS smx_ros2_bridge smx_ros2_msg fmt::fmt)
