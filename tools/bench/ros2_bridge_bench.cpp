// smx_bench_ros2_bridge: what the Ros2Bridge adds per VGA cloud, beside the plain smx transport, in
// one run. A TabletopSimulator host publishes its 640x480 cloud at --rate Hz on /bench/points; one
// host runs a Ros2Bridge mirroring it as sensor_msgs/PointCloud2 on rt/bench/points, another a
// Ros2Bridge taking that ROS 2 topic as its camera and publishing /bench/camera. This process reads
// all three with readers of its own and measures, per cloud (paired by its stamp, which every hop
// keeps), the one-way latency from the stamp:
//   plain smx            /bench/points      smx PointCloud, as any reader of another process gets it
//   mirror out           rt/bench/points    the bridge's PointCloud2
//   mirror out + in      /bench/camera      the cloud back in smx from that ROS 2 topic
// Added per cloud: mirror out minus plain, and camera in (the third minus the second). Targets:
// each <= 5 ms (median). Exit status 0 unless the benchmark itself could not run.
#include "bench_process.h"

#include <smx/any_topic.h>
#include <smx/client.h>

#include <smx/msg/type_support.h>
#include <smx/msg/types.h>

#include <sensor_msgsPubSubTypes.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

namespace smx::bench {
namespace {

int64_t wallNs()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// Arrival times (wall clock, ns) by stamp, from the listener thread of one reader.
class Arrivals
{
  public:
    // `stampOf` reads the stamp of a taken sample.
    explicit Arrivals(int64_t (*stampOf)(const void*)) : stampOf_(stampOf) {}
    void operator()(const void* sample)
    {
        const int64_t now = wallNs();
        std::lock_guard<std::mutex> lock(mutex_);
        at_.emplace(stampOf_(sample), now);
    }
    std::map<int64_t, int64_t> arrivals() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return at_;
    }

  private:
    int64_t (*stampOf_)(const void*);
    mutable std::mutex mutex_;
    std::map<int64_t, int64_t> at_;
};

struct Options
{
    int domain = 77;
    double rate = 5;
    double seconds = 20;
    double warmup = 3;
};

void writeScenario(const std::string& file, double rate)
{
    std::ofstream(file) << fmt::format(R"(scenario: ros2_bridge_bench
components:
  - name: simulator
    type: TabletopSimulator
    properties: {{scene: {}/config/scenes/two_boxes.yaml, seed: 1, rate_hz: {}}}
    outputs: {{cloud: /bench/points, ground_truth: /bench/truth, hand: /bench/hand, push_result: /bench/push_result}}
  - name: out
    type: Ros2Bridge
    inputs: {{cloud: /bench/points}}
  - name: in
    type: Ros2Bridge
    properties: {{camera_points_ros_topic: /bench/points}}
    outputs: {{camera: /bench/camera}}
)",
                                       SMX_SOURCE_DIR, rate);
}

struct Row
{
    std::string what;
    std::vector<double> ms;  // one-way latency per cloud
};

void printRow(const Row& r, size_t clouds)
{
    fmt::print("  {:<40} {:>7} {:>10.2f} {:>10.2f} {:>10.2f}\n", r.what, fmt::format("{}/{}", r.ms.size(), clouds),
               median(r.ms), percentile(r.ms, 90), r.ms.empty() ? 0.0 : *std::max_element(r.ms.begin(), r.ms.end()));
}

int run(const Options& o)
{
    const std::string dir = fmt::format("/tmp/smx_bench_ros2_bridge_{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string scenario = dir + "/scenario.yaml";
    writeScenario(scenario, o.rate);
    setenv("SMX_PLUGIN_PATH", SMX_BENCH_PLUGINS_DIR, 1);

    Client p(o.domain);
    auto smxStamp = [](const void* s) { return static_cast<const msg::PointCloud*>(s)->header().stamp_ns(); };
    Arrivals plain(smxStamp), camera(smxStamp);
    Arrivals mirror([](const void* s) {
        const auto& h = static_cast<const sensor_msgs::msg::dds_::PointCloud2_*>(s)->header();
        return int64_t(h.stamp().sec()) * 1000000000 + h.stamp().nanosec();
    });
    using Ros = sensor_msgs::msg::dds_::PointCloud2_;
    static const msg::MessageType rosType = [] {
        msg::MessageType t = msg::foreignType<sensor_msgs::msg::dds_::PointCloud2_PubSubType>();
        t.create = []() -> void* { return new Ros(); };
        t.destroy = [](void* s) { delete static_cast<Ros*>(s); };
        return t;
    }();
    AnyReader plainReader(p, "/bench/points", msg::typeOf<msg::PointCloud>(), std::ref(plain), dds::kReaderProfile);
    AnyReader mirrorReader(p, "rt/bench/points", rosType, std::ref(mirror), "smx_ros2_reader");
    AnyReader cameraReader(p, "/bench/camera", msg::typeOf<msg::PointCloud>(), std::ref(camera), dds::kReaderProfile);

    std::vector<std::unique_ptr<Child>> hosts;
    for (const char* process : {"out", "in", "simulator"}) {
        hosts.push_back(spawn(process,
                              {SMX_BENCH_SMX_BINARY, "host", "--scenario", scenario, "--process", process, "--domain",
                               std::to_string(o.domain)},
                              fmt::format("{}/{}.log", dir, process), SIGTERM));
    }
    fmt::print("smx_bench_ros2_bridge: VGA PointCloud at {} Hz for {} s (after {} s warm-up), domain {}; logs in {}\n",
               o.rate, o.seconds, o.warmup, o.domain, dir);
    const auto t0 = Clock::now();
    // Hosts start in about 2 s; the last second is not measured (clouds still on their way at the stop).
    const int64_t measureFrom = wallNs() + int64_t((o.warmup + 2) * 1e9);
    const int64_t measureTo = measureFrom + int64_t(o.seconds * 1e9);
    while (seconds(Clock::now() - t0) < o.warmup + 2 + o.seconds + 1) {
        for (auto& h : hosts) {
            if (!h->alive()) {
                fmt::print(stderr, "smx_bench_ros2_bridge: host '{}' ended ({}); its log {}:\n{}\n", h->name(),
                           h->describeExit(), h->log(), h->logTail());
                return 1;
            }
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    for (auto& h : hosts) h->stop(SIGTERM, std::chrono::seconds(3));

    // Clouds stamped in the measuring window, as the plain reader got them.
    const auto a = plain.arrivals(), b = mirror.arrivals(), c = camera.arrivals();
    Row plainRow{"plain smx (/bench/points)", {}}, outRow{"mirror out (rt/bench/points)", {}},
        inRow{"mirror out + camera in (/bench/camera)", {}}, addedOut{"added: mirror out", {}},
        addedIn{"added: camera in", {}};
    size_t clouds = 0;
    for (const auto& [stamp, at] : a) {
        if (stamp < measureFrom || stamp >= measureTo) continue;
        ++clouds;
        plainRow.ms.push_back((at - stamp) / 1e6);
        auto m = b.find(stamp);
        if (m == b.end()) continue;
        outRow.ms.push_back((m->second - stamp) / 1e6);
        addedOut.ms.push_back((m->second - at) / 1e6);
        auto k = c.find(stamp);
        if (k == c.end()) continue;
        inRow.ms.push_back((k->second - stamp) / 1e6);
        addedIn.ms.push_back((k->second - m->second) / 1e6);
    }
    fmt::print("\n  {:<40} {:>7} {:>10} {:>10} {:>10}\n", "one way, per cloud", "clouds", "median ms", "p90 ms", "max ms");
    for (const Row* r : {&plainRow, &outRow, &inRow, &addedOut, &addedIn}) printRow(*r, clouds);
    if (clouds == 0 || addedIn.ms.empty()) {
        fmt::print(stderr, "smx_bench_ros2_bridge: no cloud went the whole way (logs in {})\n", dir);
        return 1;
    }
    auto verdict = [](double v) { return v <= 5.0 ? "PASS" : "MISS"; };
    fmt::print("\nmirror out adds {:.2f} ms per VGA cloud (median; target <= 5 ms) {}\n", median(addedOut.ms),
               verdict(median(addedOut.ms)));
    fmt::print("camera in adds {:.2f} ms per VGA cloud (median; target <= 5 ms) {}\n", median(addedIn.ms),
               verdict(median(addedIn.ms)));
    fmt::print("lost: {} of {} clouds on the ROS 2 topic, {} of {} back in smx\n", clouds - outRow.ms.size(), clouds,
               clouds - inRow.ms.size(), clouds);
    return 0;
}

}  // namespace
}  // namespace smx::bench

int main(int argc, char** argv)
{
    smx::bench::Options o;
    CLI::App app{"The Ros2Bridge's cost per VGA cloud, mirror out and camera in, beside the plain smx transport"};
    app.add_option("--domain", o.domain, "DDS domain");
    app.add_option("--rate", o.rate, "clouds per second")->check(CLI::Range(0.5, 30.0));
    app.add_option("--seconds", o.seconds, "seconds measured")->check(CLI::Range(1.0, 3600.0));
    app.add_option("--warmup", o.warmup, "seconds before measuring")->check(CLI::Range(0.0, 60.0));
    CLI11_PARSE(app, argc, argv);
    try {
        return smx::bench::run(o);
    } catch (const std::exception& e) {
        fmt::print(stderr, "smx_bench_ros2_bridge: {}\n", e.what());
        return 1;
    }
}
