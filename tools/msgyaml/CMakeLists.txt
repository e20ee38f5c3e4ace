# smx_msg_yaml: every smx message as YAML and back, driven by the IDL text (smx_idl_text), for `smx test`.
add_library(smx_msg_yaml SHARED
  src/idl_parser.cpp src/decode.cpp src/encode.cpp src/match.cpp src/numbers.cpp src/example.cpp src/typed.cpp)
target_include_directories(smx_msg_yaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smx_msg_yaml PUBLIC yaml-cpp PRIVATE smx_framework smx_msg fmt::fmt)
smx_warnings(smx_msg_yaml)
