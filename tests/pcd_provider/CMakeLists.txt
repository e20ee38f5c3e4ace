# Unit tests for smx_pcd_provider: PCD files and folders, TUM RGB-D folders (files written by the tests,
# plus one of the repository's PCL clouds).
find_package(PCL REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_executable(smx_pcd_provider_tests pcd_tests.cpp rgbd_folder_tests.cpp)
target_link_libraries(smx_pcd_provider_tests PRIVATE smx_pcd_provider pcl_io opencv_imgcodecs smx_catch_main)
target_compile_definitions(smx_pcd_provider_tests PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
smx_warnings(smx_pcd_provider_tests)
catch_discover_tests(smx_pcd_provider_tests TEST_PREFIX "pcd_provider: ")
