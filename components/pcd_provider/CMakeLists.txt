# smx_pcd_provider: listing and loading PCD files (no DDS); smx_pcd_provider_component: the PcdProvider component.
find_package(PCL REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

add_library(smx_pcd_provider SHARED src/pcd_files.cpp src/rgbd_folder.cpp)
target_include_directories(smx_pcd_provider PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_pcd_provider SYSTEM PUBLIC ${PCL_INCLUDE_DIRS})
target_link_libraries(smx_pcd_provider PUBLIC pcl_common smx_perception_rgbd PRIVATE pcl_io opencv_core opencv_imgcodecs)
smx_warnings(smx_pcd_provider)

smx_plugin(smx_pcd_provider_component SOURCES component/pcd_provider_plugin.cpp LIBS smx_pcd_provider smx_perception)
