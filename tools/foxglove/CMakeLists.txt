# smx_foxglove: Foxglove views of smx messages (foxglove::PointCloud, RawImage, PoseInFrame) from their
# CDR, and the view channels of an MCAP file; for `smx record` and `smx convert --foxglove`.
add_library(smx_foxglove SHARED src/foxglove.cpp)
target_include_directories(smx_foxglove PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_foxglove PUBLIC smx_mcap PRIVATE fmt::fmt smx_perception_colour)
smx_warnings(smx_foxglove)
