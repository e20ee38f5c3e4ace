# Unit tests for smx_perception (plain data, plus one PCD file from the shared data when present) and
# smx_perception_xmeans.
find_package(PCL REQUIRED COMPONENTS common io)

add_executable(smx_perception_tests pcl_tests.cpp opencv_tests.cpp xmeans_tests.cpp)
target_link_libraries(smx_perception_tests PRIVATE smx_perception smx_perception_xmeans pcl_io smx_catch_main)
target_compile_definitions(smx_perception_tests PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
smx_warnings(smx_perception_tests)
catch_discover_tests(smx_perception_tests TEST_PREFIX "perception: ")
