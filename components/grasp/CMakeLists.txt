# smx_grasp: the corrective reactions of visual collision detection during grasping (plain data).
find_package(Eigen3 REQUIRED NO_MODULE)
add_library(smx_grasp SHARED src/correction.cpp src/executor.cpp)
target_include_directories(smx_grasp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_grasp PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
smx_warnings(smx_grasp)

smx_plugin(smx_grasp_component SOURCES component/grasp_plugin.cpp LIBS smx_grasp)
target_include_directories(smx_grasp_component PRIVATE ${PROJECT_SOURCE_DIR}/perception/include)
