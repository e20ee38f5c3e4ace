if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mcap/CMakeLists.txt)
  add_subdirectory(mcap)
endif()

file(GLOB SMX_TOOL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/smx/*.cpp)
if(SMX_TOOL_SOURCES)
  find_package(nlohmann_json REQUIRED)
  add_executable(smx ${SMX_TOOL_SOURCES})
  target_link_libraries(smx PRIVATE smx_framework CLI11::CLI11 yaml-cpp nlohmann_json::nlohmann_json)
  smx_warnings(smx)
endif()

if(SMX_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/eval/CMakeLists.txt)
  add_subdirectory(eval)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/view/CMakeLists.txt)
  add_subdirectory(view)
endif()
