# Fuzz targets (issue 9): the scenario loader and sample validation. In every build each target is
# linked with a replay main that runs it over its seed corpus and its regressions (the inputs that
# once crashed it): the ctests "fuzz replay: <target>". With -DSMX_FUZZ=ON (clang; tools/fuzz/run.sh)
# they are linked with libFuzzer instead, with ASan and UBSan.
foreach(target scenario validate)
  if(SMX_FUZZ)
    add_executable(smx_fuzz_${target} fuzz_${target}.cpp)
    target_link_options(smx_fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(smx_fuzz_${target} fuzz_${target}.cpp replay_main.cpp)
    add_test(NAME "fuzz replay: ${target}"
      COMMAND smx_fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  endif()
  target_link_libraries(smx_fuzz_${target} PRIVATE smx_framework)
  smx_warnings(smx_fuzz_${target})
endforeach()
