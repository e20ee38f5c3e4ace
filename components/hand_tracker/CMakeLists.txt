# smx_hand_tracker: the particle-filter hand tracker of the visual collision detection paper (III-A) on plain
# OpenCV images (no DDS), with the perception layer's hand geometry; smx_hand_tracker_component: the HandTracker component.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(smx_hand_tracker SHARED src/hand_tracker.cpp)
target_include_directories(smx_hand_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_hand_tracker PUBLIC smx_perception_hand smx_perception_rgbd opencv_core PRIVATE opencv_imgproc)
smx_warnings(smx_hand_tracker)

smx_plugin(smx_hand_tracker_component SOURCES component/hand_tracker_plugin.cpp LIBS smx_hand_tracker smx_perception opencv_imgproc)
