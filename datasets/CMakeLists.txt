# The synthetic data sets, beside the simulator (issue 28 item 3): the generators that stand in for a
# paper's recordings, out of the algorithm libraries they feed. Namespace smx::datasets, headers
# smx/datasets/*.h; one library per data set, so that a plugin links only the one it plays, and
# smx_datasets for all of them.

find_package(Eigen3 REQUIRED NO_MODULE)

# Scripted manipulation demonstrations as scene graphs (Aksoy et al., sections 3.1 and 4.3;
# DEMONSTRATIONS.md), for smx_sec.
add_library(smx_datasets_sec SHARED src/demonstrations.cpp)
target_include_directories(smx_datasets_sec PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_datasets_sec PUBLIC smx_sec)
smx_warnings(smx_datasets_sec)

# CAD-like shapes, their sampled and viewed clouds with edge labels, the pose scenes (Jorgensen, Buch,
# Kraft, sections 4 and 6.2), for smx_ecsad.
find_package(PCL REQUIRED COMPONENTS common kdtree)
add_library(smx_datasets_ecsad SHARED src/shapes.cpp)
target_include_directories(smx_datasets_ecsad PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_datasets_ecsad SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_datasets_ecsad PUBLIC Eigen3::Eigen pcl_common PRIVATE smx_perception_search)
if(TARGET FLANN::FLANN)
  target_link_libraries(smx_datasets_ecsad PRIVATE FLANN::FLANN)
endif()
smx_warnings(smx_datasets_ecsad)

# Free-form meshes (OFF, data/meshes/) in cluttered scenes with true poses and Mian et al.'s occlusion
# (Jorgensen, Buch, Kraft, section 6.2; issue 29), for smx_ecsad's free-form evaluation.
add_library(smx_datasets_freeform SHARED src/freeform.cpp)
target_link_libraries(smx_datasets_freeform PUBLIC smx_datasets_ecsad PRIVATE smx_perception_search)
if(TARGET FLANN::FLANN)
  target_link_libraries(smx_datasets_freeform PRIVATE FLANN::FLANN)
endif()
smx_warnings(smx_datasets_freeform)

# The multi-view work cell on the simulator's renderer (Mustafa et al., section IV-A), for smx_multiview.
add_library(smx_datasets_multiview SHARED src/multiview.cpp)
target_include_directories(smx_datasets_multiview PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_datasets_multiview PUBLIC smx_multiview smx_simulator)
smx_warnings(smx_datasets_multiview)

# Synthetic image pairs with ego-motion, moving patches and a drawn hand, for smx_collision.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(smx_datasets_collision SHARED src/collision_scene.cpp)
target_include_directories(smx_datasets_collision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_datasets_collision PUBLIC smx_collision opencv_core PRIVATE opencv_imgproc)
smx_warnings(smx_datasets_collision)

add_library(smx_datasets INTERFACE)
target_link_libraries(smx_datasets INTERFACE smx_datasets_sec smx_datasets_ecsad smx_datasets_freeform smx_datasets_multiview
  smx_datasets_collision)
