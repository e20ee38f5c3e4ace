# smx_eval: offline evaluation of the LCCP + push-verification loop, in-process on the algorithm
# libraries (no DDS). `smx eval ...` execs this binary, so PCL and Bullet stay out of `smx` itself.
find_package(PCL REQUIRED COMPONENTS common features filters search kdtree io)
find_package(nlohmann_json REQUIRED)

add_executable(smx_eval main.cpp common.cpp push_verification.cpp visual_collision.cpp sec_learning.cpp ecsad_edges.cpp ecsad_pose.cpp multiview.cpp lccp_osd.cpp)
target_link_libraries(smx_eval PRIVATE smx_simulator smx_lccp smx_push_verifier smx_evaluator smx_collision smx_grasp smx_hand_tracker smx_sec smx_ecsad smx_multiview smx_datasets smx_pcd_provider pcl_features pcl_filters pcl_search pcl_kdtree pcl_io opencv_imgproc opencv_imgcodecs
  fmt::fmt nlohmann_json::nlohmann_json CLI11::CLI11)
target_compile_definitions(smx_eval PRIVATE SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_eval)

# The ObjectRecognizer's model (components/multiview): trained by smx_eval into the build tree.
add_custom_command(OUTPUT ${SMX_MULTIVIEW_MODEL}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/models
  COMMAND $<TARGET_FILE:smx_eval> multiview --write-model ${SMX_MULTIVIEW_MODEL} --model-only
  DEPENDS smx_eval
  COMMENT "Training the multi-view recognition model into ${SMX_MULTIVIEW_MODEL} (about 2 min)"
  VERBATIM)
add_custom_target(smx_multiview_model ALL DEPENDS ${SMX_MULTIVIEW_MODEL})
