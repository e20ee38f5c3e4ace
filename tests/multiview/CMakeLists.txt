# Unit tests for smx_multiview on plain data: the colour calibration, CIELAB, textlets, relations and
# histograms with known answers, the forest; the ObjectRecognizer plugin in an in-process host pairing
# shots with their truth.
file(GLOB SMX_MULTIVIEW_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(smx_multiview_tests ${SMX_MULTIVIEW_TESTS})
target_link_libraries(smx_multiview_tests PRIVATE smx_multiview smx_datasets_multiview smx_framework smx_catch_main)
target_compile_definitions(smx_multiview_tests PRIVATE SMX_MULTIVIEW_PLUGIN="$<TARGET_FILE:smx_multiview_component>")
add_dependencies(smx_multiview_tests smx_multiview_component smx_multiview_model)
smx_warnings(smx_multiview_tests)
catch_discover_tests(smx_multiview_tests TEST_PREFIX "multiview: ")
