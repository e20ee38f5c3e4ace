# Unit tests for smx_multiview on plain data: the colour calibration, CIELAB, textlets, relations and
# histograms with known answers, the forest.
file(GLOB SMX_MULTIVIEW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_multiview_tests ${SMX_MULTIVIEW_TESTS})
target_link_libraries(smx_multiview_tests PRIVATE smx_multiview smx_multiview_sim Catch2::Catch2)
smx_warnings(smx_multiview_tests)
catch_discover_tests(smx_multiview_tests TEST_PREFIX "multiview: ")
