# Unit tests for smx_lccp (synthetic clouds built in code, scenes rendered by the
# simulator library, plus one PCD file from the shared data when present).
find_package(PCL REQUIRED COMPONENTS common io segmentation)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_executable(smx_lccp_tests lccp_tests.cpp fig1_tests.cpp organized_tests.cpp room_tests.cpp
  noise_filter_tests.cpp)
target_link_libraries(smx_lccp_tests PRIVATE smx_lccp smx_pcd_provider smx_simulator smx_evaluator pcl_io
  pcl_segmentation opencv_imgcodecs smx_catch_main)
target_compile_definitions(smx_lccp_tests PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_lccp_tests)
catch_discover_tests(smx_lccp_tests TEST_PREFIX "lccp: ")
