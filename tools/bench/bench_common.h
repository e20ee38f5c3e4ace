// Shared by the transport benchmarks (smx_bench_transport, smx_bench_crosshost) and their plugins
// (BenchPing, BenchEcho, BenchStreamPing): the test cloud, the structure in which BenchPing leaves
// its measurements and the way the benchmark finds it, a metric of a component's status.
#pragma once

#include <smx/msg/types.h>
#include <smx/params.h>

#include <dlfcn.h>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::bench {

// The test cloud's size: properties `width` and `height` of BenchPing and BenchStreamPing.
struct CloudSize
{
    int64_t width = 640;
    int64_t height = 480;
};

inline const ParamBindings<CloudSize>& cloudSizeBindings()
{
    return bindOnce<CloudSize>([](ParamBindings<CloudSize>& b) {
        b.bind("width", &CloudSize::width).range(1, 8192).description("cloud width");
        b.bind("height", &CloudSize::height).range(1, 8192).description("cloud height");
    });
}

// An organized cloud as a 640x480 depth camera would see it: a wall 3 m away, a floor, a ball
// in front, sensor noise, and invalid (NaN) pixels along the left border and scattered (~3 %).
// Labels: 0 invalid, 1 wall, 2 floor, 3 ball.
inline void fillCloud(msg::LabeledPointCloud& c, uint32_t width, uint32_t height)
{
    const size_t n = size_t(width) * height;
    c.width(width);
    c.height(height);
    c.header().frame_id("camera_depth_optical_frame");
    std::vector<float>& xyz = c.xyz();
    std::vector<uint8_t>& rgb = c.rgb();
    std::vector<uint32_t>& labels = c.labels();
    xyz.resize(3 * n);
    rgb.resize(3 * n);
    labels.resize(n);
    const float fx = 525.0f * width / 640.0f, fy = 525.0f * height / 480.0f;
    const float cx = (width - 1) / 2.0f, cy = (height - 1) / 2.0f;
    const float bx = 0.25f, by = 0.15f, bz = 1.6f, br = 0.35f;  // ball
    const float nan = std::numeric_limits<float>::quiet_NaN();
    uint32_t rng = 12345;
    for (uint32_t v = 0; v < height; ++v) {
        for (uint32_t u = 0; u < width; ++u) {
            const size_t i = size_t(v) * width + u;
            rng = rng * 1664525u + 1013904223u;
            const float dx = (u - cx) / fx, dy = (v - cy) / fy;  // ray (dx, dy, 1)
            float z = 3.0f;
            uint32_t label = 1;
            if (dy > 0 && 0.8f / dy < z) {
                z = 0.8f / dy;
                label = 2;
            }
            // Ball: |t*d - b|^2 = r^2, t is z since d.z = 1.
            const float a = dx * dx + dy * dy + 1, b = -2 * (dx * bx + dy * by + bz);
            const float k = bx * bx + by * by + bz * bz - br * br;
            const float disc = b * b - 4 * a * k;
            if (disc >= 0) {
                const float t = (-b - std::sqrt(disc)) / (2 * a);
                if (t > 0 && t < z) {
                    z = t;
                    label = 3;
                }
            }
            const bool invalid = u < 8 || (rng >> 24) < 8;
            if (invalid) {
                xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = nan;
                rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 0;
                labels[i] = 0;
                continue;
            }
            z += ((rng >> 8 & 0xffff) / 65535.0f - 0.5f) * 0.003f * z * z;  // depth noise ~ z^2
            xyz[3 * i] = dx * z;
            xyz[3 * i + 1] = dy * z;
            xyz[3 * i + 2] = z;
            const float shade = std::fmax(0.2f, 1.0f - z / 4.0f);
            const uint8_t base[4][3] = {{0, 0, 0}, {200, 190, 170}, {120, 90, 60}, {220, 40, 30}};
            for (int ch = 0; ch < 3; ++ch) rgb[3 * i + ch] = static_cast<uint8_t>(base[label][ch] * shade);
            labels[i] = label;
        }
    }
}

// Seconds as a steady_clock duration: the periods, settling times and deadlines of the benchmarks
// and their plugins.
inline std::chrono::steady_clock::duration steadySeconds(double s)
{
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

// Bytes of point data (xyz + rgb + labels), without header and CDR overhead.
inline size_t payloadBytes(const msg::LabeledPointCloud& c)
{
    return c.xyz().size() * sizeof(float) + c.rgb().size() + c.labels().size() * sizeof(uint32_t);
}

// What BenchPing measured. It lives in the plugin; the benchmark finds it with
// dlsym(kResultsSymbol) (plugins are loaded RTLD_LOCAL, so it cannot be linked).
struct PingResults
{
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<double> rttMs;  // measured round trips, after the warm-up
    int lost = 0;               // measured samples that timed out (resent)
    int warmupLost = 0;         // warm-up samples that timed out
    double publishMsSum = 0;    // time spent in Output::publish, every cloud
    int publishCount = 0;
    int burstSent = 0;
    int burstReceived = 0;
    double burstSeconds = 0;    // first send of the burst to last echo
    bool done = false;
    std::string error;

    void reset()
    {
        std::lock_guard<std::mutex> lock(mutex);
        rttMs.clear();
        lost = warmupLost = burstSent = burstReceived = 0;
        burstSeconds = publishMsSum = 0;
        publishCount = 0;
        done = false;
        error.clear();
    }
};

inline constexpr const char* kResultsSymbol = "smx_bench_ping_results";

// In a bench plugin: the exported function `symbol` that returns its one `Results` (found by
// pluginResults below).
#define SMX_BENCH_EXPORT_RESULTS(Results, symbol)                                                     \
    extern "C" __attribute__((visibility("default"))) Results* symbol()                                \
    {                                                                                                  \
        static Results results;                                                                        \
        return &results;                                                                               \
    }

// The results a bench plugin exports as `symbol` (a function returning Results*), from the plugin
// file `lib` that loadPlugins has loaded (RTLD_LOCAL, so found with dlsym, not linked).
template <class Results> Results* pluginResults(const std::string& lib, const char* symbol)
{
    void* handle = dlopen(lib.c_str(), RTLD_NOW | RTLD_NOLOAD);
    if (!handle) throw std::runtime_error(lib + " is not loaded: " + dlerror());
    auto fn = reinterpret_cast<Results* (*)()>(dlsym(handle, symbol));
    dlclose(handle);  // still loaded by loadPlugins
    if (!fn) throw std::runtime_error(lib + ": no symbol " + symbol);
    return fn();
}

// The value of the metric `key` in a component's status; "" when it has none.
inline std::string metricOf(const msg::ComponentStatus& s, const std::string& key)
{
    for (const auto& kv : s.metrics()) {
        if (kv.key() == key) return kv.value();
    }
    return "";
}

// The word after a target's line.
inline std::string passMiss(bool ok)
{
    return ok ? "PASS" : "MISS";
}

}  // namespace smx::bench
