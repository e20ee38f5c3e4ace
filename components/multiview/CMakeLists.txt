# smx_multiview: multi-view object instance recognition (Mustafa, Pugeault, Buch, Krueger; the
# deliverable's section 2.6) on plain data: colorimetric calibration (section III-C), 3D textlets
# (III-D, a documented substitute), relations and their histograms (III-E to III-G), the random forest
# (III-H), the per-object pipeline with PCL's table removal and clustering (III-A). No DDS, no PCL in
# the headers.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenCV REQUIRED COMPONENTS core ml)
find_package(PCL REQUIRED COMPONENTS common search kdtree features registration segmentation sample_consensus)

add_library(smx_multiview SHARED src/color.cpp src/checker.cpp src/model.cpp src/textlets.cpp src/relations.cpp src/forest.cpp src/recognizer.cpp src/instance_pose.cpp)
target_include_directories(smx_multiview PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_multiview SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS} ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_multiview PUBLIC Eigen3::Eigen PRIVATE smx_perception_forest opencv_core opencv_ml pcl_common pcl_search pcl_kdtree pcl_features
  pcl_registration pcl_segmentation pcl_sample_consensus)
# GCC 12 reports Eigen's umeyama inside PCL's registration as reading past a Vector3f (a known false
# positive of -Warray-bounds with Eigen's vectorized 3-vectors), as in smx_ecsad's pose.cpp.
set_source_files_properties(src/instance_pose.cpp PROPERTIES COMPILE_OPTIONS "-Wno-array-bounds")
smx_warnings(smx_multiview)

# The components: the simulated work cell (on the data set smx_datasets_multiview, datasets/), the
# per-camera colour calibration, the recognizer.
smx_plugin(smx_multiview_component SOURCES component/multiview_simulator.cpp component/color_calibrator.cpp component/object_recognizer.cpp
  LIBS smx_multiview smx_datasets_multiview smx_perception fmt::fmt)
# The ObjectRecognizer's default model: generated output, made at build time in the build tree by
# smx_eval (tools/eval/CMakeLists.txt, target smx_multiview_model, about 2 min).
set(SMX_MULTIVIEW_MODEL ${CMAKE_BINARY_DIR}/models/multiview_objects.yml.gz CACHE INTERNAL "")
target_compile_definitions(smx_multiview_component PRIVATE SMX_MULTIVIEW_MODEL="${SMX_MULTIVIEW_MODEL}")
