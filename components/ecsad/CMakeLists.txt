# smx_ecsad: the ECSAD descriptor (Jorgensen, Buch, Kraft, section 3) on plain data (descriptor.h, Eigen
# only) and over PCL clouds (ecsad_estimation.h); edge confidences, the forest and the thinning of
# sections 4-5 (edges.h).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL REQUIRED COMPONENTS common filters kdtree search features registration)
find_package(OpenCV REQUIRED COMPONENTS core ml flann)
find_package(OpenMP REQUIRED) # the PCL tutorial reference uses the OMP normal and FPFH estimators

add_library(smx_ecsad SHARED src/descriptor.cpp src/ecsad_estimation.cpp src/edges.cpp src/pose.cpp)
target_include_directories(smx_ecsad PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_ecsad SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_include_directories(smx_ecsad SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(smx_ecsad PUBLIC Eigen3::Eigen pcl_common PRIVATE smx_perception_search smx_perception_forest pcl_filters pcl_kdtree pcl_search pcl_features pcl_segmentation pcl_sample_consensus
  pcl_registration opencv_core opencv_ml opencv_flann OpenMP::OpenMP_CXX)
# The pose's descriptor matching searches FLANN's exact k-d tree (the library PCL's k-d trees use).
if(TARGET FLANN::FLANN)
  target_link_libraries(smx_ecsad PRIVATE FLANN::FLANN)
endif()
smx_warnings(smx_ecsad)
# GCC 12 reports Eigen's umeyama (used by PCL's registration and ours) as reading past a Vector3f through an
# SSE load, a known false positive of -Warray-bounds with Eigen's vectorized 3-vectors; off for this file only.
set_source_files_properties(src/pose.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")

smx_plugin(smx_ecsad_component SOURCES component/edge_detector.cpp component/pose_estimator.cpp LIBS smx_ecsad smx_perception smx_pcd_provider fmt::fmt
  opencv_imgproc opencv_imgcodecs)
