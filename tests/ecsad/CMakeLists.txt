# Unit tests for smx_ecsad on synthetic shapes with known answers (planes, convex and concave edges).
file(GLOB SMX_ECSAD_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_ecsad_tests ${SMX_ECSAD_TESTS})
target_link_libraries(smx_ecsad_tests PRIVATE smx_ecsad Catch2::Catch2)
smx_warnings(smx_ecsad_tests)
catch_discover_tests(smx_ecsad_tests TEST_PREFIX "ecsad: ")
