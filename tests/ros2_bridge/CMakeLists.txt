# smx_ros2_bridge on plain data: PointCloud2 layouts both ways, depth + colour images, ROS 2 names;
# and the bridge's camera input on ROS 2 messages (component/ros2_input.cpp): each malformed sample
# refused with its kind.
add_executable(smx_ros2_bridge_tests point_cloud2_tests.cpp ros2_input_tests.cpp
  ${PROJECT_SOURCE_DIR}/components/ros2_bridge/component/ros2_input.cpp)
target_include_directories(smx_ros2_bridge_tests PRIVATE ${PROJECT_SOURCE_DIR}/components/ros2_bridge/component)
target_link_libraries(smx_ros2_bridge_tests PRIVATE smx_ros2_bridge smx_ros2_msg fmt::fmt smx_catch_main)
smx_warnings(smx_ros2_bridge_tests)
catch_discover_tests(smx_ros2_bridge_tests TEST_PREFIX "ros2_bridge: ")
