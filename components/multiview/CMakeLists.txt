# smx_multiview: multi-view object instance recognition (Mustafa, Pugeault, Buch, Krueger; the
# deliverable's section 2.6) on plain data: colorimetric calibration (section III-C), 3D textlets
# (III-D, a documented substitute), relations and their histograms (III-E to III-G), the random forest
# (III-H). No DDS, no PCL in the headers.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core ml)

add_library(smx_multiview SHARED src/color.cpp src/textlets.cpp src/relations.cpp src/forest.cpp)
target_include_directories(smx_multiview PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_multiview SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(smx_multiview PUBLIC Eigen3::Eigen PRIVATE opencv_core opencv_ml)
smx_warnings(smx_multiview)
