# The synthetic data sets (datasets/): counts, determinism, the documented scripts and noise, the sensors'
# views, the multi-view work cell's cameras and lighting.
file(GLOB SMX_DATASETS_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_datasets_tests ${SMX_DATASETS_TESTS})
target_link_libraries(smx_datasets_tests PRIVATE smx_datasets smx_catch_main)
smx_warnings(smx_datasets_tests)
catch_discover_tests(smx_datasets_tests TEST_PREFIX "datasets: ")
