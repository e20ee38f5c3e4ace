# smx_evaluator: segmentation measures and report writing on plain data; SegmentationEvaluator plugin.
find_package(nlohmann_json REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(smx_evaluator SHARED src/measures.cpp src/report.cpp src/osd.cpp)
target_include_directories(smx_evaluator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# report.h uses nlohmann::json and cv::Mat, so both are part of the interface.
target_link_libraries(smx_evaluator PUBLIC nlohmann_json::nlohmann_json opencv_core PRIVATE opencv_imgcodecs smx_perception_colour)
smx_warnings(smx_evaluator)

smx_plugin(smx_evaluator_component SOURCES component/segmentation_evaluator.cpp component/segmentation_pictures.cpp LIBS smx_evaluator)
