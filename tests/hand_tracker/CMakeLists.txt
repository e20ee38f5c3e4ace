# Unit tests for smx_hand_tracker on images rendered by the simulator's library (grasp scenes, the hand
# placed, the head camera): marker localisation, tracking against a biased forward kinematics, the interval
# around FK, the hand out of view, the cues; the plugin in an in-process host pairing images with their FK.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_executable(smx_hand_tracker_tests hand_tracker_tests.cpp pairing_tests.cpp)
target_link_libraries(smx_hand_tracker_tests PRIVATE smx_hand_tracker smx_simulator smx_framework opencv_imgproc smx_catch_main)
target_compile_definitions(smx_hand_tracker_tests PRIVATE SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SMX_HAND_TRACKER_PLUGIN="$<TARGET_FILE:smx_hand_tracker_component>")
smx_warnings(smx_hand_tracker_tests)
catch_discover_tests(smx_hand_tracker_tests TEST_PREFIX "hand_tracker: ")

# The component over DDS (real `smx run` / `smx host` processes): the smx test script hand_tracker_dds.yaml.
add_dependencies(smx_hand_tracker_tests smx_hand_tracker_component smx_simulator_component)
add_test(NAME "hand_tracker: over DDS, simulator image and hand_fk in, a camera-frame hand per image out"
  COMMAND $<TARGET_FILE:smx> test ${CMAKE_CURRENT_SOURCE_DIR}/hand_tracker_dds.yaml
    --junit ${CMAKE_BINARY_DIR}/test-results/hand_tracker_dds.xml)
set_tests_properties("hand_tracker: over DDS, simulator image and hand_fk in, a camera-frame hand per image out"
  PROPERTIES RUN_SERIAL TRUE TIMEOUT 180)
