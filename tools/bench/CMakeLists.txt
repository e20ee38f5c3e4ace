# Transport benchmark: raw Fast DDS (default QoS, smx QoS) against smx ports, plus startup, idle
# and shutdown of a five-process scenario. Run build/bin/smx_bench_transport (see README.md).
#
# The bench plugin (BenchPing, BenchEcho) goes to its own directory, off the default plugin path;
# the benchmark puts that directory on SMX_PLUGIN_PATH for the processes it starts.
set(SMX_BENCH_PLUGIN_DIR ${CMAKE_BINARY_DIR}/bench_plugins)

smx_plugin(smx_bench_components
  SOURCES bench_ping.cpp bench_echo.cpp
  OUTPUT_DIR ${SMX_BENCH_PLUGIN_DIR})
target_include_directories(smx_bench_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(smx_bench_transport transport_bench.cpp)
target_include_directories(smx_bench_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_transport PRIVATE smx_framework CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(smx_bench_transport PRIVATE
  SMX_BENCH_PLUGIN_DIR="${SMX_BENCH_PLUGIN_DIR}"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>")
# Everything it starts: the smx tool, the bench plugin, and the examples plugin (startup scenario).
add_dependencies(smx_bench_transport smx smx_bench_components smx_examples_component)
smx_warnings(smx_bench_transport)

# Perception benchmark (issue 3): the LccpSegmenter component in an `smx host` process against PCL
# called directly, the push analysis time, the simulator's render time. Run
# build/bin/smx_bench_perception (see README.md).
find_package(PCL REQUIRED COMPONENTS common segmentation sample_consensus octree search kdtree features)
add_executable(smx_bench_perception perception_bench.cpp lccp_direct.cpp lccp_component_client.cpp
  lccp_conversions.cpp render_baselines.cpp)
target_include_directories(smx_bench_perception PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# Bullet for the ray-test baseline; its paths are the simulator's (components/simulator).
target_include_directories(smx_bench_perception SYSTEM PRIVATE ${SMX_BULLET_INCLUDE_DIR} ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_bench_perception PRIVATE smx_framework smx_perception smx_lccp smx_push_verifier smx_simulator
  pcl_segmentation pcl_sample_consensus pcl_octree pcl_search pcl_kdtree pcl_features
  ${SMX_BULLET_COLLISION} ${SMX_BULLET_LINEARMATH} CLI11::CLI11)
target_compile_definitions(smx_bench_perception PRIVATE
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>")
# What it starts: the smx tool and the LccpSegmenter plugin.
add_dependencies(smx_bench_perception smx smx_lccp_component)
smx_warnings(smx_bench_perception)

# Monitoring benchmark: three `smx host` processes (examples plugin) with status publishing on and off.
add_executable(smx_bench_monitor monitor_bench.cpp)
target_include_directories(smx_bench_monitor PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_monitor PRIVATE smx_framework CLI11::CLI11)
target_compile_definitions(smx_bench_monitor PRIVATE
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>"
  SMX_BENCH_EXAMPLES_DIR="$<TARGET_FILE_DIR:smx_examples_component>")
add_dependencies(smx_bench_monitor smx smx_examples_component)
smx_warnings(smx_bench_monitor)

# Recording benchmark: a TabletopSimulator host publishing VGA clouds, `smx record` of them.
add_executable(smx_bench_record record_bench.cpp)
target_include_directories(smx_bench_record PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_record PRIVATE smx_mcap CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_record PRIVATE
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>"
  SMX_BENCH_PLUGINS_DIR="$<TARGET_FILE_DIR:smx_simulator_component>")
add_dependencies(smx_bench_record smx smx_simulator_component)
smx_warnings(smx_bench_record)

# Collision detection benchmark (issue 5): CollisionDetector's step on VGA against plain Farneback.
add_executable(smx_bench_collision collision_bench.cpp)
target_link_libraries(smx_bench_collision PRIVATE smx_collision smx_datasets_collision opencv_imgproc opencv_imgcodecs opencv_video
  CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_collision PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
smx_warnings(smx_bench_collision)

# Hand tracking benchmark (issue 5, item 2): HandTracker against a biased FK on rendered grasp approaches.
add_executable(smx_bench_hand_tracker hand_tracker_bench.cpp)
target_link_libraries(smx_bench_hand_tracker PRIVATE smx_hand_tracker smx_simulator opencv_imgproc CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_hand_tracker PRIVATE SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_bench_hand_tracker)

# SEC similarity benchmark (issue 6): appendix B's measure, branch and bound vs exhaustive, 10 x 20 target.
add_executable(smx_bench_sec sec_bench.cpp)
target_link_libraries(smx_bench_sec PRIVATE smx_sec CLI11::CLI11 fmt::fmt)
smx_warnings(smx_bench_sec)

# ECSAD benchmark (issue 7): ECSAD against PCL's FPFH and SHOT on the same points. Run
# build/bin/smx_bench_ecsad (see README.md).
find_package(PCL REQUIRED COMPONENTS common io features filters search kdtree)
add_executable(smx_bench_ecsad ecsad_bench.cpp)
target_include_directories(smx_bench_ecsad SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_bench_ecsad PRIVATE smx_ecsad pcl_io pcl_features pcl_filters pcl_search pcl_kdtree
  CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_ecsad PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
smx_warnings(smx_bench_ecsad)

# Pose estimation benchmark (issue 7): section 6.2's edge variant against the surface variant on the same
# scenes. Run build/bin/smx_bench_ecsad_pose (see README.md).
add_executable(smx_bench_ecsad_pose ecsad_pose_bench.cpp)
target_include_directories(smx_bench_ecsad_pose SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_bench_ecsad_pose PRIVATE smx_ecsad smx_datasets_ecsad pcl_io pcl_common CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_ecsad_pose PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_bench_ecsad_pose)

# Multi-view recognition benchmark (issue 8): the time from three views to an object id. Run
# build/bin/smx_bench_multiview (see components/multiview/README.md).
add_executable(smx_bench_multiview multiview_bench.cpp)
target_link_libraries(smx_bench_multiview PRIVATE smx_multiview smx_datasets_multiview CLI11::CLI11 fmt::fmt)
smx_warnings(smx_bench_multiview)

# Slow-consumer benchmark (issue 9): a 1 Hz SlowCloudSink (examples) behind a 30 Hz VGA TabletopSimulator,
# its resident memory over two minutes.
add_executable(smx_bench_slow_consumer slow_consumer_bench.cpp)
target_include_directories(smx_bench_slow_consumer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_slow_consumer PRIVATE CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_slow_consumer PRIVATE
  SMX_BENCH_EXAMPLES_DIR="$<TARGET_FILE_DIR:smx_examples_component>"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>")
add_dependencies(smx_bench_slow_consumer smx smx_examples_component smx_simulator_component)
smx_warnings(smx_bench_slow_consumer)

# Zero-copy benchmark (issue 10): one-way delivery of a VGA labeled cloud between two processes,
# a plain type through data sharing with loans against the serialized path and Fast DDS's defaults.
add_executable(smx_bench_zero_copy zero_copy_bench.cpp)
target_include_directories(smx_bench_zero_copy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_zero_copy PRIVATE smx_framework CLI11::CLI11 fmt::fmt)
smx_warnings(smx_bench_zero_copy)

# Segmentation benchmark (issue 10, build item 2): LccpSegmenter with the organized supervoxels against
# PCL's, on the real cloud and the simulated scenes. Run build/bin/smx_bench_segmentation (README.md).
add_executable(smx_bench_segmentation segmentation_bench.cpp)
target_link_libraries(smx_bench_segmentation PRIVATE smx_lccp smx_simulator smx_evaluator pcl_io CLI11::CLI11
  fmt::fmt)
target_compile_definitions(smx_bench_segmentation PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_bench_segmentation)

# Dashboard benchmark: `smx dashboard` following the main scenario, N event streams from loopback.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
add_executable(smx_bench_dashboard dashboard_bench.cpp)
target_include_directories(smx_bench_dashboard PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_dashboard PRIVATE smx_framework CLI11::CLI11 fmt::fmt PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
target_compile_definitions(smx_bench_dashboard PRIVATE
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>"
  SMX_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(smx_bench_dashboard smx smx_simulator_component)
smx_warnings(smx_bench_dashboard)

# Ros2Bridge benchmark (issue 25): a simulator host's VGA cloud, a bridge mirroring it to ROS 2 and a
# bridge taking it back as a camera; the latency each adds beside the plain smx transport.
add_executable(smx_bench_ros2_bridge ros2_bridge_bench.cpp)
target_include_directories(smx_bench_ros2_bridge PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_ros2_bridge PRIVATE smx_framework smx_ros2_msg CLI11::CLI11 fmt::fmt)
target_compile_definitions(smx_bench_ros2_bridge PRIVATE
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>"
  SMX_BENCH_PLUGINS_DIR="$<TARGET_FILE_DIR:smx_simulator_component>")
add_dependencies(smx_bench_ros2_bridge smx smx_simulator_component smx_ros2_bridge_component)
smx_warnings(smx_bench_ros2_bridge)

# Cross-host benchmark (issue 26, item 2): a VGA cloud stream between two network namespaces (veth,
# UDP only), raw Fast DDS (default QoS, tuned) against smx ports, quiet and under smx_cpu_hog. Needs
# root. Run build/bin/smx_bench_crosshost (see README.md).
# BenchStreamPing (the ping side of the smx variant) is a plugin beside the bench plugin, so that the
# echo's `smx host` knows its type when it validates the scenario.
smx_plugin(smx_bench_crosshost_components
  SOURCES crosshost_ping.cpp
  OUTPUT_DIR ${SMX_BENCH_PLUGIN_DIR})
target_include_directories(smx_bench_crosshost_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_executable(smx_bench_crosshost crosshost_bench.cpp)
target_include_directories(smx_bench_crosshost PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_crosshost PRIVATE smx_framework CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(smx_bench_crosshost PRIVATE
  SMX_BENCH_PLUGIN_DIR="${SMX_BENCH_PLUGIN_DIR}"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>"
  SMX_BENCH_CPU_HOG="$<$<TARGET_EXISTS:smx_cpu_hog>:$<TARGET_FILE:smx_cpu_hog>>")
# What it starts: smx host (the echo side), BenchEcho and BenchStreamPing, and the CPU hog once the
# target exists (defined elsewhere, possibly after this directory: checked at the end of the configure).
add_dependencies(smx_bench_crosshost smx smx_bench_components smx_bench_crosshost_components)
function(smx_bench_crosshost_hog)
  if(TARGET smx_cpu_hog)
    add_dependencies(smx_bench_crosshost smx_cpu_hog)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL smx_bench_crosshost_hog)
smx_warnings(smx_bench_crosshost)
