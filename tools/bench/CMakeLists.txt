# Transport benchmark: raw Fast DDS (default QoS, smx QoS) against smx ports, plus startup, idle
# and shutdown of a five-process scenario. Run build/bin/smx_bench_transport (see README.md).
#
# The bench plugin (BenchPing, BenchEcho) goes to its own directory, off the default plugin path;
# the benchmark puts that directory on SMX_PLUGIN_PATH for the processes it starts.
set(SMX_BENCH_PLUGIN_DIR ${CMAKE_BINARY_DIR}/bench_plugins)

# One benchmark program: its sources (the folder's headers on the include path), the libraries it links
# besides CLI11 and fmt, its compile definitions, and the targets it starts as processes (built before
# it; with `smx` among them, SMX_BENCH_SMX_BINARY names the smx tool).
#   smx_bench(<name> SOURCES ... [LIBS ...] [DEFINITIONS ...] [STARTS ...])
function(smx_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS;DEFINITIONS;STARTS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${B_LIBS} CLI11::CLI11 fmt::fmt)
  if("smx" IN_LIST B_STARTS)
    list(APPEND B_DEFINITIONS SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>")
  endif()
  if(B_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${B_DEFINITIONS})
  endif()
  if(B_STARTS)
    add_dependencies(${name} ${B_STARTS})
  endif()
  smx_warnings(${name})
endfunction()

smx_plugin(smx_bench_components
  SOURCES bench_ping.cpp bench_echo.cpp
  OUTPUT_DIR ${SMX_BENCH_PLUGIN_DIR})
target_include_directories(smx_bench_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Everything it starts: the smx tool, the bench plugin, and the examples plugin (startup scenario).
smx_bench(smx_bench_transport SOURCES transport_bench.cpp LIBS smx_framework ${CMAKE_DL_LIBS}
  DEFINITIONS SMX_BENCH_PLUGIN_DIR="${SMX_BENCH_PLUGIN_DIR}"
  STARTS smx smx_bench_components smx_examples_component)

# Perception benchmark (issue 3): the LccpSegmenter component in an `smx host` process against PCL
# called directly, the push analysis time, the simulator's render time. Run
# build/bin/smx_bench_perception (see README.md).
find_package(PCL REQUIRED COMPONENTS common segmentation sample_consensus octree search kdtree features)
# What it starts: the smx tool and the LccpSegmenter plugin.
smx_bench(smx_bench_perception
  SOURCES perception_bench.cpp lccp_direct.cpp lccp_component_client.cpp lccp_conversions.cpp render_baselines.cpp
  LIBS smx_framework smx_perception smx_lccp smx_push_verifier smx_simulator
    pcl_segmentation pcl_sample_consensus pcl_octree pcl_search pcl_kdtree pcl_features
    ${SMX_BULLET_COLLISION} ${SMX_BULLET_LINEARMATH}
  DEFINITIONS SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STARTS smx smx_lccp_component)
# Bullet for the ray-test baseline; its paths are the simulator's (components/simulator).
target_include_directories(smx_bench_perception SYSTEM PRIVATE ${SMX_BULLET_INCLUDE_DIR} ${PCL_INCLUDE_DIRS})

# Monitoring benchmark: three `smx host` processes (examples plugin) with status publishing on and off.
smx_bench(smx_bench_monitor SOURCES monitor_bench.cpp LIBS smx_framework
  DEFINITIONS SMX_BENCH_EXAMPLES_DIR="$<TARGET_FILE_DIR:smx_examples_component>"
  STARTS smx smx_examples_component)

# Recording benchmark: a TabletopSimulator host publishing VGA clouds, `smx record` of them.
smx_bench(smx_bench_record SOURCES record_bench.cpp LIBS smx_mcap
  DEFINITIONS SMX_BENCH_PLUGINS_DIR="$<TARGET_FILE_DIR:smx_simulator_component>"
  STARTS smx smx_simulator_component)

# Collision detection benchmark (issue 5): CollisionDetector's step on VGA against plain Farneback.
smx_bench(smx_bench_collision SOURCES collision_bench.cpp
  LIBS smx_collision smx_datasets_collision opencv_imgproc opencv_imgcodecs opencv_video
  DEFINITIONS SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Hand tracking benchmark (issue 5, item 2): HandTracker against a biased FK on rendered grasp approaches.
smx_bench(smx_bench_hand_tracker SOURCES hand_tracker_bench.cpp LIBS smx_hand_tracker smx_simulator opencv_imgproc
  DEFINITIONS SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# SEC similarity benchmark (issue 6): appendix B's measure, branch and bound vs exhaustive, 10 x 20 target.
smx_bench(smx_bench_sec SOURCES sec_bench.cpp LIBS smx_sec)

# ECSAD benchmark (issue 7): ECSAD against PCL's FPFH and SHOT on the same points. Run
# build/bin/smx_bench_ecsad (see README.md).
find_package(PCL REQUIRED COMPONENTS common io features filters search kdtree)
smx_bench(smx_bench_ecsad SOURCES ecsad_bench.cpp
  LIBS smx_ecsad pcl_io pcl_features pcl_filters pcl_search pcl_kdtree
  DEFINITIONS SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_include_directories(smx_bench_ecsad SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# Pose estimation benchmark (issue 7): section 6.2's edge variant against the surface variant on the same
# scenes. Run build/bin/smx_bench_ecsad_pose (see README.md).
smx_bench(smx_bench_ecsad_pose SOURCES ecsad_pose_bench.cpp LIBS smx_ecsad smx_datasets_ecsad pcl_io pcl_common
  DEFINITIONS SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data" SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(smx_bench_ecsad_pose SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})

# ECSAD match diagnosis (issue 29 item 3): descriptor distances of true and wrong counterparts, what the
# matching returns and where a pose's time goes, on the free-form benchmark's scenes
# (components/ecsad/README.md). Run build/bin/smx_bench_ecsad_matches.
smx_bench(smx_bench_ecsad_matches SOURCES ecsad_match_diagnosis.cpp
  LIBS smx_ecsad smx_datasets_freeform smx_perception_search
  DEFINITIONS SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET FLANN::FLANN)
  target_link_libraries(smx_bench_ecsad_matches PRIVATE FLANN::FLANN)
endif()

# Multi-view recognition benchmark (issue 8): the time from three views to an object id. Run
# build/bin/smx_bench_multiview (see components/multiview/README.md).
smx_bench(smx_bench_multiview SOURCES multiview_bench.cpp LIBS smx_multiview smx_datasets_multiview)

# Slow-consumer benchmark (issue 9): a 1 Hz SlowCloudSink (examples) behind a 30 Hz VGA TabletopSimulator,
# its resident memory over two minutes.
smx_bench(smx_bench_slow_consumer SOURCES slow_consumer_bench.cpp
  DEFINITIONS SMX_BENCH_EXAMPLES_DIR="$<TARGET_FILE_DIR:smx_examples_component>"
  STARTS smx smx_examples_component smx_simulator_component)

# Zero-copy benchmark (issue 10): one-way delivery of a VGA labeled cloud between two processes,
# a plain type through data sharing with loans against the serialized path and Fast DDS's defaults.
smx_bench(smx_bench_zero_copy SOURCES zero_copy_bench.cpp LIBS smx_framework)

# Segmentation benchmark (issue 10, build item 2): LccpSegmenter with the organized supervoxels against
# PCL's, on the real cloud and the simulated scenes. Run build/bin/smx_bench_segmentation (README.md).
smx_bench(smx_bench_segmentation SOURCES segmentation_bench.cpp LIBS smx_lccp smx_simulator smx_evaluator pcl_io
  DEFINITIONS SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data" SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Dashboard benchmark: `smx dashboard` following the main scenario, N event streams from loopback.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(nlohmann_json REQUIRED)
smx_bench(smx_bench_dashboard SOURCES dashboard_bench.cpp
  LIBS smx_framework PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
  DEFINITIONS SMX_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  STARTS smx smx_simulator_component)

# Ros2Bridge benchmark (issue 25): a simulator host's VGA cloud, a bridge mirroring it to ROS 2 and a
# bridge taking it back as a camera; the latency each adds beside the plain smx transport.
smx_bench(smx_bench_ros2_bridge SOURCES ros2_bridge_bench.cpp LIBS smx_framework smx_ros2_msg
  DEFINITIONS SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SMX_BENCH_PLUGINS_DIR="$<TARGET_FILE_DIR:smx_simulator_component>"
  STARTS smx smx_simulator_component smx_ros2_bridge_component)

# Cross-host benchmark (issue 26, item 2): a VGA cloud stream between two network namespaces (veth,
# UDP only), raw Fast DDS (default QoS, tuned) against smx ports, quiet and under smx_cpu_hog. Needs
# root. Run build/bin/smx_bench_crosshost (see README.md).
# BenchStreamPing (the ping side of the smx variant) is a plugin beside the bench plugin, so that the
# echo's `smx host` knows its type when it validates the scenario.
smx_plugin(smx_bench_crosshost_components
  SOURCES crosshost_ping.cpp
  OUTPUT_DIR ${SMX_BENCH_PLUGIN_DIR})
target_include_directories(smx_bench_crosshost_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# What it starts: smx host (the echo side), BenchEcho and BenchStreamPing, and the CPU hog once the
# target exists (defined elsewhere, possibly after this directory: checked at the end of the configure).
smx_bench(smx_bench_crosshost SOURCES crosshost_bench.cpp LIBS smx_framework ${CMAKE_DL_LIBS}
  DEFINITIONS SMX_BENCH_PLUGIN_DIR="${SMX_BENCH_PLUGIN_DIR}"
    SMX_BENCH_CPU_HOG="$<$<TARGET_EXISTS:smx_cpu_hog>:$<TARGET_FILE:smx_cpu_hog>>"
  STARTS smx smx_bench_components smx_bench_crosshost_components)
function(smx_bench_crosshost_hog)
  if(TARGET smx_cpu_hog)
    add_dependencies(smx_bench_crosshost smx_cpu_hog)
  endif()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL smx_bench_crosshost_hog)
