# Verification of segmentation by pushing (Schiebener, Ude, Asfour). The algorithm library, on
# plain data; the PushVerifier plugin comes with the motion estimation (ICP) in a later step.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
add_library(smx_push_verifier SHARED src/change_detection.cpp src/push_planning.cpp src/motion.cpp src/initial_poses.cpp
  src/session.cpp)
target_include_directories(smx_push_verifier PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_push_verifier PUBLIC Eigen3::Eigen smx_perception_xmeans smx_perception_rgbd PRIVATE Threads::Threads)
smx_warnings(smx_push_verifier)

smx_plugin(smx_push_verifier_component SOURCES component/push_verifier_plugin.cpp LIBS smx_push_verifier)
