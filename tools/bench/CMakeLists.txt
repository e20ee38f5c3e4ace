# Transport benchmark: raw Fast DDS (default QoS, smx QoS) against smx ports, plus startup, idle
# and shutdown of a five-process scenario. Run build/bin/smx_bench_transport (see README.md).
#
# The bench plugin (BenchPing, BenchEcho) goes to its own directory, off the default plugin path;
# the benchmark puts that directory on SMX_PLUGIN_PATH for the processes it starts.
set(SMX_BENCH_PLUGIN_DIR ${CMAKE_BINARY_DIR}/bench_plugins)

smx_plugin(smx_bench_components
  SOURCES bench_ping.cpp bench_echo.cpp
  OUTPUT_DIR ${SMX_BENCH_PLUGIN_DIR})
target_include_directories(smx_bench_components PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(smx_bench_transport transport_bench.cpp)
target_include_directories(smx_bench_transport PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smx_bench_transport PRIVATE smx_framework CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(smx_bench_transport PRIVATE
  SMX_BENCH_PLUGIN_DIR="${SMX_BENCH_PLUGIN_DIR}"
  SMX_BENCH_SMX_BINARY="$<TARGET_FILE:smx>")
# Everything it starts: the smx tool, the bench plugin, and the examples plugin (startup scenario).
add_dependencies(smx_bench_transport smx smx_bench_components smx_examples)
smx_warnings(smx_bench_transport)
