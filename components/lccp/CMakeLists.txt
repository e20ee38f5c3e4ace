# smx_lccp: LCCP segmentation on plain PCL clouds (no DDS); smx_lccp_component: the LccpSegmenter component.
find_package(PCL REQUIRED COMPONENTS common segmentation sample_consensus octree search kdtree features)

add_library(smx_lccp SHARED src/lccp_segmenter.cpp src/organized_supervoxels.cpp)
target_include_directories(smx_lccp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_lccp SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_lccp PUBLIC pcl_common PRIVATE pcl_segmentation pcl_sample_consensus pcl_octree pcl_search
  pcl_kdtree pcl_features Threads::Threads)
smx_warnings(smx_lccp)

smx_plugin(smx_lccp_component SOURCES component/lccp_plugin.cpp LIBS smx_lccp smx_perception)
