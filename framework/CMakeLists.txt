file(GLOB SMX_FRAMEWORK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(smx_framework SHARED ${SMX_FRAMEWORK_SOURCES})
# In batches (cmake/SmxTargets.cmake): its sources share the Fast DDS and message headers.
smx_unity_build(smx_framework)
target_include_directories(smx_framework PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_framework
  PUBLIC smx_msg fastrtps fastcdr spdlog::spdlog fmt::fmt Threads::Threads
  PRIVATE yaml-cpp ${CMAKE_DL_LIBS})
target_compile_definitions(smx_framework PRIVATE
  SMX_BUILD_PLUGIN_DIR="${SMX_PLUGIN_DIR}"
  SMX_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
smx_warnings(smx_framework)
