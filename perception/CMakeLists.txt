# smx_perception: the perception layer the components share: conversions between smx messages and
# PCL / OpenCV / Eigen types, and label colours.
find_package(PCL REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(smx_perception SHARED src/pcl.cpp src/opencv.cpp)
target_include_directories(smx_perception PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The public headers use pcl::PointCloud and cv::Mat, so both are part of the interface.
# Imported targets: their include dirs reach consumers as SYSTEM dirs, so PCL warnings don't trip -Werror.
target_link_libraries(smx_perception PUBLIC smx_msg pcl_common opencv_core)
smx_warnings(smx_perception)

# smx_perception_colour: the label colours alone (smx/perception/hsv.h, header only, no dependencies), for
# the evaluator's pictures and the Foxglove views without PCL or OpenCV.
add_library(smx_perception_colour INTERFACE)
target_include_directories(smx_perception_colour INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# smx_perception_xmeans: x-means clustering (smx/perception/xmeans.h, Eigen only), for the push verification's
# new hypotheses and the collision detection's flow clusters.
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(smx_perception_xmeans SHARED src/xmeans.cpp)
target_include_directories(smx_perception_xmeans PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_perception_xmeans PUBLIC Eigen3::Eigen)
smx_warnings(smx_perception_xmeans)

# smx_perception_hand: the hand's geometry (smx/perception/hand.h, header only, Eigen only), which the
# simulator renders and the hand tracker predicts.
add_library(smx_perception_hand INTERFACE)
target_include_directories(smx_perception_hand INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_perception_hand INTERFACE Eigen3::Eigen)

# smx_perception_search: one-query-at-a-time nearest-neighbour search in a PCL cloud on FLANN's single
# k-d tree (smx/perception/point_search.h, header only), for ECSAD and the shape data set.
add_library(smx_perception_search INTERFACE)
target_include_directories(smx_perception_search INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_perception_search INTERFACE pcl_common)

# smx_perception_rgbd: the plain organized RGB-D cloud and pinhole intrinsics (smx/perception/rgbd_cloud.h,
# header only, Eigen only), which the push verification analyses and the TUM RGB-D reader loads.
add_library(smx_perception_rgbd INTERFACE)
target_include_directories(smx_perception_rgbd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_perception_rgbd INTERFACE Eigen3::Eigen)

# smx_perception_forest: random forests on OpenCV's RTrees (smx/perception/random_forest.h), as the ECSAD
# edge detector and the multi-view recognizer train and load them.
find_package(OpenCV REQUIRED COMPONENTS core ml)
add_library(smx_perception_forest SHARED src/random_forest.cpp)
target_include_directories(smx_perception_forest PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_perception_forest PUBLIC opencv_core opencv_ml)
smx_warnings(smx_perception_forest)
