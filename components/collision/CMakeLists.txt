# smx_collision: visual collision detection on plain OpenCV images (no DDS), with the perception layer's
# x-means; smx_collision_component: the CollisionDetector component.
find_package(OpenCV REQUIRED COMPONENTS core imgproc video calib3d imgcodecs)

add_library(smx_collision SHARED src/collision_detector.cpp src/depth_cue.cpp)
target_include_directories(smx_collision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_collision PUBLIC smx_perception_xmeans opencv_core PRIVATE opencv_imgproc opencv_video
  opencv_calib3d opencv_imgcodecs)
smx_warnings(smx_collision)

smx_plugin(smx_collision_component SOURCES component/collision_plugin.cpp LIBS smx_collision smx_perception opencv_imgproc)
