# smx_convert: conversions between smx messages and PCL / OpenCV types.
find_package(PCL REQUIRED COMPONENTS common io)
find_package(OpenCV REQUIRED COMPONENTS core imgproc)

add_library(smx_convert SHARED src/pcl.cpp src/opencv.cpp)
target_include_directories(smx_convert PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# The public headers use pcl::PointCloud and cv::Mat, so both are part of the interface.
# Imported targets: their include dirs reach consumers as SYSTEM dirs, so PCL warnings don't trip -Werror.
target_link_libraries(smx_convert PUBLIC smx_msg pcl_common opencv_core)
smx_warnings(smx_convert)

# smx_colour: label colours (header only, no dependencies), for the evaluator's pictures and the
# Foxglove views.
add_library(smx_colour INTERFACE)
target_include_directories(smx_colour INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
