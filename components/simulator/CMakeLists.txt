# TabletopSimulator: Bullet physics world, analytic ray-cast RGB-D renderer, scenes from YAML.
find_package(Eigen3 REQUIRED)
find_path(SMX_BULLET_INCLUDE_DIR btBulletDynamicsCommon.h PATH_SUFFIXES bullet REQUIRED)
find_library(SMX_BULLET_DYNAMICS BulletDynamics REQUIRED)
find_library(SMX_BULLET_COLLISION BulletCollision REQUIRED)
find_library(SMX_BULLET_LINEARMATH LinearMath REQUIRED)

# The algorithm library: no DDS, unit-testable on plain data.
add_library(smx_simulator STATIC src/scene.cpp src/world.cpp src/renderer.cpp src/hand.cpp src/grasp.cpp)
set_target_properties(smx_simulator PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(smx_simulator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smx_simulator SYSTEM PRIVATE ${SMX_BULLET_INCLUDE_DIR})
target_link_libraries(smx_simulator PUBLIC Eigen3::Eigen smx_perception_hand PRIVATE yaml-cpp fmt::fmt Threads::Threads
  ${SMX_BULLET_DYNAMICS} ${SMX_BULLET_COLLISION} ${SMX_BULLET_LINEARMATH})
smx_warnings(smx_simulator)

# The plugin: ports and properties around the library, in parts that share one World.
smx_plugin(smx_simulator_component SOURCES component/simulator_plugin.cpp component/table_top.cpp
  component/head_camera.cpp component/hand_and_object.cpp component/grasping.cpp component/scene_graph_publisher.cpp
  LIBS smx_simulator)
