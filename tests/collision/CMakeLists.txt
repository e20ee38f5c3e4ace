# Unit tests for smx_collision: synthetic image pairs made in code (ego-motion, an object moving in front
# of the hand, a distractor, motion under the hand), region and fingertip geometry, plus the two real
# Kinect frames from the shared data when present; the plugin in an in-process host pairing images with
# their hand and object poses.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_executable(smx_collision_tests collision_tests.cpp depth_cue_tests.cpp pairing_tests.cpp)
target_link_libraries(smx_collision_tests PRIVATE smx_collision smx_datasets_collision smx_framework opencv_imgproc opencv_imgcodecs smx_catch_main)
target_compile_definitions(smx_collision_tests PRIVATE SMX_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  SMX_COLLISION_PLUGIN="$<TARGET_FILE:smx_collision_component>")
add_dependencies(smx_collision_tests smx_collision_component)
smx_warnings(smx_collision_tests)
catch_discover_tests(smx_collision_tests TEST_PREFIX "collision: ")
