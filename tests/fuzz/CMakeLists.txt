# Fuzz targets (issues 9 and 26): the scenario loader, sample validation, the dashboard's HTTP API and
# the Ros2Bridge's reading of ROS 2 samples. In every build each target is linked with a replay main
# that runs it over its seed corpus and its regressions (the inputs that once crashed it): the ctests
# "fuzz replay: <target>". With -DSMX_FUZZ=ON (clang; tools/fuzz/run.sh) they are linked with
# libFuzzer instead, with ASan and UBSan.
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
foreach(target scenario validate dashboard ros2_bridge)
  if(SMX_FUZZ)
    add_executable(smx_fuzz_${target} fuzz_${target}.cpp)
    target_link_options(smx_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(smx_fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME "fuzz replay: ${target}"
      COMMAND smx_fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  smx_warnings(smx_fuzz_${target})
endforeach()
target_link_libraries(smx_fuzz_scenario PRIVATE smx_framework)
target_link_libraries(smx_fuzz_validate PRIVATE smx_framework)
# The dashboard's API without its DDS side (tools/smx/dashboard_http.cpp), built in here: the fuzz
# build has no tools/.
target_sources(smx_fuzz_dashboard PRIVATE ${PROJECT_SOURCE_DIR}/tools/smx/dashboard_http.cpp)
target_include_directories(smx_fuzz_dashboard PRIVATE ${PROJECT_SOURCE_DIR}/tools/smx)
target_link_libraries(smx_fuzz_dashboard PRIVATE fmt::fmt nlohmann_json::nlohmann_json PkgConfig::HTTPLIB)
# The bridge's plain-data conversions and its reading of ROS 2 messages (components/ros2_bridge/),
# built in here: the fuzz build has no components/.
target_sources(smx_fuzz_ros2_bridge PRIVATE ${PROJECT_SOURCE_DIR}/components/ros2_bridge/src/point_cloud2.cpp
  ${PROJECT_SOURCE_DIR}/components/ros2_bridge/component/ros2_input.cpp)
target_include_directories(smx_fuzz_ros2_bridge PRIVATE ${PROJECT_SOURCE_DIR}/components/ros2_bridge/include
  ${PROJECT_SOURCE_DIR}/components/ros2_bridge/component)
target_link_libraries(smx_fuzz_ros2_bridge PRIVATE smx_ros2_msg smx_framework fmt::fmt)
