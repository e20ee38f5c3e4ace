# Foxglove views (smx_foxglove) on plain data, and `smx convert --foxglove` read by Foxglove's own
# decoders (@foxglove/omgidl-parser, @foxglove/omgidl-serialization; node modules from tools/setup.sh).
add_executable(smx_foxglove_tests foxglove_tests.cpp)
target_link_libraries(smx_foxglove_tests PRIVATE smx_foxglove smx_msg smx_catch_main)
smx_warnings(smx_foxglove_tests)
catch_discover_tests(smx_foxglove_tests TEST_PREFIX "foxglove: ")

add_executable(smx_foxglove_sample write_sample.cpp)
target_link_libraries(smx_foxglove_sample PRIVATE smx_mcap smx_msg smx_idl_text)
smx_warnings(smx_foxglove_sample)

add_test(NAME "foxglove: smx convert --foxglove read by Foxglove's decoders"
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_convert.sh $<TARGET_FILE:smx> $<TARGET_FILE:smx_foxglove_sample>
          ${PROJECT_SOURCE_DIR}/tests/mcap/check_foxglove.js ${CMAKE_BINARY_DIR}/node/node_modules
          ${CMAKE_CURRENT_BINARY_DIR}/convert_check)
set_tests_properties("foxglove: smx convert --foxglove read by Foxglove's decoders" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
