# smx_mcap: MCAP files written and read by smx's own code from the public specification (mcap.dev/spec).
find_package(ZLIB REQUIRED)
add_library(smx_mcap SHARED src/mcap.cpp)
target_include_directories(smx_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_mcap PRIVATE ZLIB::ZLIB fmt::fmt)
smx_warnings(smx_mcap)
