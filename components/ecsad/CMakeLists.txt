# smx_ecsad: the ECSAD descriptor (Jorgensen, Buch, Kraft, section 3) on plain data (descriptor.h, Eigen
# only) and over PCL clouds (ecsad_estimation.h); edge confidences, the forest and the thinning of
# sections 4-5 (edges.h).
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(PCL REQUIRED COMPONENTS common filters kdtree search)
find_package(OpenCV REQUIRED COMPONENTS core ml)

add_library(smx_ecsad SHARED src/descriptor.cpp src/ecsad_estimation.cpp src/edges.cpp src/shapes.cpp)
target_include_directories(smx_ecsad PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_ecsad SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_include_directories(smx_ecsad SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(smx_ecsad PUBLIC Eigen3::Eigen pcl_common PRIVATE pcl_filters pcl_kdtree pcl_search opencv_core
  opencv_ml)
smx_warnings(smx_ecsad)

smx_plugin(smx_ecsad_plugin SOURCES plugin/edge_detector.cpp LIBS smx_ecsad smx_convert fmt::fmt)
