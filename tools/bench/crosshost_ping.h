// BenchStreamPing (smx_bench_crosshost): sends a LabeledPointCloud at a fixed rate through an smx
// Output, the way a camera component does, and takes the echoes (BenchEcho in another process) on an
// Input; records the round trip of every cloud. It lives in the plugin smx_bench_crosshost_components
// (so that `smx host` on the echo side knows the type when it validates the scenario); the benchmark
// reads its results with dlsym(kStreamPingSymbol), as smx_bench_transport does BenchPing's.
#pragma once

#include <atomic>
#include <mutex>
#include <vector>

namespace smx::bench {

struct StreamPingResults
{
    std::mutex mutex;
    std::vector<double> rttMs; // per cloud in send order; < 0: no echo
    double publishMsSum = 0;
    int published = 0;
    bool publishFailed = false;
    std::atomic<bool> done{false}; // every cloud sent, and each came back or timeout_s passed after the last
};

inline constexpr const char* kStreamPingSymbol = "smx_bench_stream_ping_results";

} // namespace smx::bench
