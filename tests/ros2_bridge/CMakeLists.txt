# smx_ros2_bridge on plain data: PointCloud2 layouts both ways, depth + colour images, ROS 2 names.
add_executable(smx_ros2_bridge_tests main.cpp point_cloud2_tests.cpp)
target_link_libraries(smx_ros2_bridge_tests PRIVATE smx_ros2_bridge Catch2::Catch2)
smx_warnings(smx_ros2_bridge_tests)
catch_discover_tests(smx_ros2_bridge_tests TEST_PREFIX "ros2_bridge: ")
