# Unit tests for smx_ecsad on synthetic shapes with known answers (planes, convex and concave edges), and on
# the free-form scenes of data/meshes/ (issue 29).
file(GLOB SMX_ECSAD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_ecsad_tests ${SMX_ECSAD_TESTS})
find_package(PCL REQUIRED COMPONENTS common io filters)
target_link_libraries(smx_ecsad_tests PRIVATE smx_ecsad smx_datasets_ecsad smx_datasets_freeform pcl_io pcl_filters smx_catch_main)
target_compile_definitions(smx_ecsad_tests PRIVATE SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_ecsad_tests)
catch_discover_tests(smx_ecsad_tests TEST_PREFIX "ecsad: ")
