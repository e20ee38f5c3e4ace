// smx_bench_transport: what smx costs over raw Fast DDS, and how a scenario starts, idles and stops.
//
//  1. Round trip of a 640x480 LabeledPointCloud between two processes, one sample at a time:
//     raw Fast DDS with default QoS, raw Fast DDS with the smx QoS profile, and smx ports
//     (BenchPing in a Host embedded here, BenchEcho in a `smx host` process). Optionally a
//     pipelined burst for throughput.
//  2. `smx run` of a five-process scenario: time until every component is connected, idle CPU and
//     RSS of each host, and how `smx run` stops on SIGINT.
//  3. One PASS/MISS line per target. Exit status 0 unless the benchmark itself could not run.
//
// The echo side of the raw modes is this binary again: `--role echo --mode default|tuned --domain D`.
#include "bench_common.h"
#include "bench_process.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/host.h>
#include <smx/plugin.h>
#include <smx/process_stats.h>
#include <smx/scenario.h>
#include <smx/status_watcher.h>

#include <smx/msg/types.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::bench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kRawPingTopic = "bench/raw/ping";
constexpr const char* kRawPongTopic = "bench/raw/pong";
constexpr double kMB = 1e6;  // MB here are 10^6 bytes

struct Options
{
    int samples = 100;
    uint32_t width = 640;
    uint32_t height = 480;
    int warmup = 10;
    bool quick = false;
    int domainBase = 150;
    int burst = 30;
    int window = 4;
    double timeoutS = 2.0;
    bool keepTemp = false;
    bool skipStartup = false;
    bool skipRoundTrips = false;
    // --role echo
    std::string role;
    std::string mode;
    int domain = 0;
};

std::string grepLine(const std::string& file, const std::string& needle)
{
    std::ifstream in(file);
    for (std::string line; std::getline(in, line);) {
        if (line.find(needle) != std::string::npos) return line;
    }
    return "";
}

// ---------------------------------------------------------------------------------------------
// Raw Fast DDS.

// Default: Fast DDS's defaults throughout. DefaultReliable: the same, but the reader RELIABLE (Fast
// DDS's default reader is BEST_EFFORT, which loses a 6 MB cloud whenever one fragment is dropped).
// Tuned: the smx QoS profiles.
enum class RawMode { Default, DefaultReliable, Tuned };
const char* modeName(RawMode m)
{
    return m == RawMode::Default ? "default" : m == RawMode::DefaultReliable ? "default-reliable" : "tuned";
}
RawMode modeFromName(const std::string& s)
{
    return s == "default" ? RawMode::Default : s == "default-reliable" ? RawMode::DefaultReliable : RawMode::Tuned;
}
ClientOptions participantOptions(RawMode m)
{
    ClientOptions c;
    c.profile = m == RawMode::Tuned ? dds::kParticipantProfile : "";
    return c;
}
std::string writerProfile(RawMode m) { return m == RawMode::Tuned ? dds::kWriterProfile : ""; }
// DefaultReliable: Fast DDS's default reader QoS with reliability RELIABLE.
EndpointQos readerQos(RawMode m)
{
    EndpointQos q(m == RawMode::Tuned ? dds::kReaderProfile : "");
    if (m == RawMode::DefaultReliable) q.reliable = true;
    return q;
}

// --role echo: takes every cloud on bench/raw/ping and writes it back on bench/raw/pong.
class RawEcho
{
  public:
    explicit RawEcho(AnyWriter& writer) : writer_(writer) {}
    // On the reader's thread; `takeMs` the take of this sample.
    void onSample(const void* sample, double takeMs)
    {
        const auto t1 = Clock::now();
        writer_.write(sample);
        std::lock_guard<std::mutex> lock(mutex_);
        takeMs_ += takeMs;
        writeMs_ += std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
        ++count_;
    }
    // One line for the parent, which reads it from the log.
    std::string summary()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return fmt::format("{} take {:.3f} ms, write {:.3f} ms per cloud (mean of {})", kEchoStatsTag,
                           count_ ? takeMs_ / count_ : 0.0, count_ ? writeMs_ / count_ : 0.0, count_);
    }
    static constexpr const char* kEchoStatsTag = "raw echo:";

  private:
    AnyWriter& writer_;
    std::mutex mutex_;
    double takeMs_ = 0, writeMs_ = 0;
    uint64_t count_ = 0;
};

int runEchoRole(const Options& o)
{
    blockStopSignals();
    RawMode mode = modeFromName(o.mode);
    Client p(o.domain, participantOptions(mode));
    const auto& type = msg::typeOf<msg::LabeledPointCloud>();
    AnyWriter writer(p, kRawPongTopic, type, writerProfile(mode));
    RawEcho echo(writer);
    std::atomic<const AnyReader*> self{nullptr};
    auto reader = std::make_unique<AnyReader>(
        p, kRawPingTopic, type,
        [&](const void* sample) {
            const AnyReader* r = self.load();
            echo.onSample(sample, r ? r->lastTakeMs() : 0.0);
        },
        readerQos(mode));
    self = reader.get();
    waitForStopSignal();
    reader.reset();
    std::cout << echo.summary() << std::endl;
    return 0;
}

// The ping side's reader: records when the echo of each tag (header.seq) arrives.
class RawPongListener
{
  public:
    void onSample(const msg::LabeledPointCloud& sample)
    {
        const auto now = Clock::now();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            const uint64_t tag = sample.header().seq();
            if (tag > latest_) {
                latest_ = tag;
                latestAt_ = now;
            }
            if (tag >= countFrom_) ++counted_;
        }
        cv_.notify_all();
    }

    // Waits for the echo of `tag`; `at` is when it was taken.
    bool waitEcho(uint64_t tag, Clock::duration timeout, Clock::time_point& at)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!cv_.wait_for(lock, timeout, [&] { return latest_ >= tag; })) return false;
        at = latestAt_;
        return true;
    }

    // Burst: counts the echoes of tags >= `from`.
    void countFrom(uint64_t from)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        countFrom_ = from;
        counted_ = 0;
    }
    // Waits until more than `seen` were counted, or `timeout`; returns the count and the latest arrival.
    int waitCount(int seen, Clock::duration timeout, Clock::time_point& at)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, timeout, [&] { return counted_ > seen; });
        at = latestAt_;
        return counted_;
    }

  private:
    std::mutex mutex_;
    std::condition_variable cv_;
    uint64_t latest_ = 0;
    Clock::time_point latestAt_;
    uint64_t countFrom_ = UINT64_MAX;
    int counted_ = 0;
};

struct ModeResult
{
    std::string label;
    bool ok = false;
    bool unusable = false;  // ran, but the transport did not deliver (a finding, not a benchmark error)
    std::string error;
    std::string qos;
    std::vector<double> rttMs;
    int lost = 0;
    int warmupLost = 0;
    int burstSent = 0;
    int burstReceived = 0;
    double burstSeconds = 0;
    std::string extra;  // e.g. the echo's own figures
    std::vector<double> deliveryMs;  // smx modes: one-way, publish() to the echo's callback, measured there
};

// `giveUpAfter`: fail when that many clouds in a row never came back before the first did.
ModeResult runRaw(RawMode mode, int domain, const Options& o, const std::string& tmp, int giveUpAfter = INT_MAX)
{
    ModeResult res;
    res.label = mode == RawMode::Default           ? "raw, default QoS"
                : mode == RawMode::DefaultReliable ? "raw, default QoS + rel. reader"
                                                   : "raw, smx QoS profile";
    try {
        auto echo = spawn("echo", {selfExe(), "--role", "echo", "--mode", modeName(mode), "--domain", std::to_string(domain)},
                          fmt::format("{}/echo_{}.log", tmp, modeName(mode)), SIGTERM);
        RawPongListener listener;  // outlives the participant's reader
        Client p(domain, participantOptions(mode));
        if (mode != RawMode::Tuned && !p.builtinTransports()) {
            throw std::runtime_error("the default participant QoS is not Fast DDS's own (is FASTRTPS_DEFAULT_PROFILES_FILE "
                                     "set, or a DEFAULT_FASTRTPS_PROFILES.xml in the working directory?)");
        }
        const auto& type = msg::typeOf<msg::LabeledPointCloud>();
        AnyWriter writer(p, kRawPingTopic, type, writerProfile(mode));
        auto reader = std::make_unique<Reader<msg::LabeledPointCloud>>(
            p, kRawPongTopic, [&](const msg::LabeledPointCloud& m) { listener.onSample(m); }, readerQos(mode));
        // Which transports and QoS the participant, writer and reader actually have.
        res.qos = fmt::format("{}; writer {}; reader {}", p.transports(), writer.qosSummary(), reader->qosSummary());
        waitUntil([&] { return writer.matched() > 0 && reader->matched() > 0; },
            *echo, std::chrono::seconds(15), "discovery of the echo process");

        msg::LabeledPointCloud cloud;
        fillCloud(cloud, o.width, o.height);
        const auto timeout = steadySeconds(o.timeoutS);
        uint64_t tag = 0;
        int completed = 0;
        double writeMsSum = 0;
        int writes = 0;
        while (completed < o.warmup + o.samples) {
            cloud.header().seq(++tag);
            const auto t0 = Clock::now();
            if (!writer.write(&cloud)) throw std::runtime_error("DataWriter::write failed");
            writeMsSum += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            ++writes;
            Clock::time_point at;
            if (!listener.waitEcho(tag, timeout, at)) {
                (completed < o.warmup ? res.warmupLost : res.lost)++;
                if (completed == 0 && res.warmupLost >= giveUpAfter) {
                    res.unusable = true;
                    throw std::runtime_error(fmt::format("none of {} clouds came back within {} s each", giveUpAfter, o.timeoutS));
                }
                if (res.lost + res.warmupLost > std::max(10, o.samples / 2)) throw std::runtime_error("too many round trips timed out");
                if (!echo->alive()) throw std::runtime_error("the echo process " + echo->describeExit() + ":\n" + echo->logTail());
                continue;  // again, with a new tag
            }
            if (completed++ >= o.warmup) res.rttMs.push_back(std::chrono::duration<double, std::milli>(at - t0).count());
        }

        if (o.burst > 0) {
            const uint64_t first = tag + 1;
            listener.countFrom(first);
            const auto start = Clock::now();
            Clock::time_point lastAt = start, lastProgress = start;
            int received = 0;
            while (received < o.burst) {
                while (res.burstSent < o.burst && res.burstSent - received < o.window) {
                    cloud.header().seq(++tag);
                    if (!writer.write(&cloud)) throw std::runtime_error("DataWriter::write failed");
                    ++res.burstSent;
                }
                int now = listener.waitCount(received, std::chrono::milliseconds(50), lastAt);
                if (now > received) {
                    received = now;
                    lastProgress = Clock::now();
                } else if (Clock::now() - lastProgress > timeout) {
                    break;  // the rest is lost
                }
            }
            res.burstReceived = received;
            res.burstSeconds = received ? seconds(lastAt - start) : 0;
        }
        reader.reset();
        echo->stop(SIGTERM, std::chrono::seconds(3));
        res.extra = fmt::format("ping write {:.3f} ms per cloud (mean); {}", writes ? writeMsSum / writes : 0.0,
                                grepLine(echo->log(), RawEcho::kEchoStatsTag));
        res.ok = true;
    } catch (const std::exception& e) {
        res.error = e.what();
    }
    return res;
}

// ---------------------------------------------------------------------------------------------
// smx ports: BenchPing in a Host embedded here, BenchEcho in a `smx host` process.

PingResults* pingResults()
{
    return pluginResults<PingResults>(std::string(SMX_BENCH_PLUGIN_DIR) + "/libsmx_bench_components.so", kResultsSymbol);
}

// `zeroCopy`: SMX_ZERO_COPY=on here and in the echo host (same machine: the zero-copy path), else
// off (the serialized path). `view`: BenchPing and BenchEcho publish from loans (Output::loan) and
// take with onView, no copy of their own.
ModeResult runSmx(int domain, const Options& o, const std::string& tmp, bool zeroCopy, bool view)
{
    ModeResult res;
    res.label = zeroCopy ? (view ? "smx ports, zero-copy, no copy" : "smx ports, zero-copy") : "smx ports, serialized";
    setenv("SMX_ZERO_COPY", zeroCopy ? "on" : "off", 1);  // read when ports are created; inherited by the child
    try {
        for (const std::string& e : loadPlugins({SMX_BENCH_PLUGIN_DIR})) throw std::runtime_error("cannot load plugin " + e);
        const std::string name = fmt::format("bench_transport_{}", getpid());
        const std::string mode = zeroCopy ? (view ? "_zc_view" : "_zc") : "";
        const std::string file = tmp + "/transport" + mode + ".yaml";
        {
            std::ofstream f(file);
            f << "# Generated by smx_bench_transport: BenchPing here, BenchEcho in its own `smx host`.\n"
              << "scenario: " << name << "\n"
              << "domain: " << domain << "\n"
              << "components:\n"
              << "  - name: ping\n"
              << "    type: BenchPing\n"
              << "    process: bench\n"
              << "    properties: {samples: " << o.samples << ", warmup: " << o.warmup << ", width: " << o.width
              << ", height: " << o.height << ", burst: " << o.burst << ", window: " << o.window
              << ", timeout_s: " << o.timeoutS << ", settle_s: 2.5, no_copy: " << (view ? "true" : "false") << "}\n"
              << "    inputs: {in: /bench/pong}\n"
              << "    outputs: {out: /bench/ping}\n"
              << "  - name: echo\n"
              << "    type: BenchEcho\n"
              << "    process: echo\n"
              << "    properties: {no_copy: " << (view ? "true" : "false") << "}\n"
              << "    inputs: {in: /bench/ping}\n"
              << "    outputs: {out: /bench/pong}\n";
        }
        Scenario scenario = loadScenario(file, Registry::instance());
        PingResults* results = pingResults();
        results->reset();

        auto echo = spawn("echo host",
                          {SMX_BENCH_SMX_BINARY, "host", "--scenario", file, "--process", "echo", "--domain",
                           std::to_string(domain)},
                          tmp + "/echo_host" + mode + ".log", SIGTERM);
        // Watches the echo's status (its copy and publish times are metrics).
        Client watcherParticipant(domain);
        StatusWatcher watcher(watcherParticipant);

        double pingPublishMs = 0;
        uint64_t pingPublishes = 0;
        Host host(scenario, "bench", domain);
        host.start();
        if (host.state("ping") == State::Failed) throw std::runtime_error("BenchPing failed in onInit (see above)");
        const auto budget = std::chrono::seconds(30) +
                            std::chrono::duration_cast<std::chrono::seconds>(
                                std::chrono::duration<double>(o.timeoutS * (o.warmup + o.samples + o.burst)));
        waitUntil(
            [&] {
                std::lock_guard<std::mutex> lock(results->mutex);
                return results->done;
            },
            *echo, std::chrono::duration_cast<std::chrono::milliseconds>(budget), "BenchPing to finish");
        host.stop();
        {
            std::lock_guard<std::mutex> lock(results->mutex);
            if (!results->error.empty()) throw std::runtime_error("BenchPing: " + results->error);
            res.rttMs = results->rttMs;
            res.lost = results->lost;
            res.warmupLost = results->warmupLost;
            res.burstSent = results->burstSent;
            res.burstReceived = results->burstReceived;
            res.burstSeconds = results->burstSeconds;
            pingPublishMs = results->publishCount ? results->publishMsSum / results->publishCount : 0;
            pingPublishes = results->publishCount;
        }
        // The echo publishes its metrics with its status, once a second.
        watcher.waitFor(
            [&](const StatusWatcher::Statuses& s) {
                auto it = s.find("echo");
                // Every cloud sent echoed (also the resent and the burst's), so the list is complete.
                return it != s.end() && it->second.scenario() == name &&
                       metricOf(it->second, "echoed") == std::to_string(pingPublishes);
            },
            std::chrono::milliseconds(2500));
        auto all = watcher.latest();
        if (auto it = all.find("echo"); it != all.end() && it->second.scenario() == name) {
            res.extra = fmt::format("ping publish {:.3f} ms per cloud (mean); BenchEcho: copy {} ms, publish {} ms per cloud (mean)",
                                    pingPublishMs, metricOf(it->second, "copy_ms_mean"), metricOf(it->second, "publish_ms_mean"));
            // The measured round trips' clouds: after the warm-up, before the burst.
            std::istringstream in(metricOf(it->second, "delivery_ms"));
            std::vector<double> all;
            for (double v; in >> v;) all.push_back(v);
            const size_t first = std::min(all.size(), static_cast<size_t>(o.warmup));
            const size_t last = std::min(all.size(), first + res.rttMs.size());
            res.deliveryMs.assign(all.begin() + static_cast<std::ptrdiff_t>(first), all.begin() + static_cast<std::ptrdiff_t>(last));
        }
        res.qos = "smx QoS profile (smx_participant, smx_writer, smx_reader)";
        echo->stop(SIGTERM, std::chrono::seconds(3));
        res.ok = true;
    } catch (const std::exception& e) {
        res.error = e.what();
    }
    return res;
}

// ---------------------------------------------------------------------------------------------
// Startup, idle and shutdown of `smx run` with five processes.

struct HostFigures
{
    std::string process;
    pid_t pid = 0;
    double cpu = 0;
    double rssMB = 0;  // VmRSS, what smx::sampleProcess reports
    double anonMB = 0, fileMB = 0, shmemMB = 0;  // its parts, from /proc/<pid>/status
};

// RssAnon, RssFile and RssShmem of /proc/<pid>/status, in MB.
void rssParts(HostFigures& h)
{
    std::ifstream in("/proc/" + std::to_string(h.pid) + "/status");
    for (std::string line; std::getline(in, line);) {
        std::istringstream ss(line);
        std::string key;
        double kb = 0;
        ss >> key >> kb;
        if (key == "RssAnon:") h.anonMB = kb * 1024 / kMB;
        if (key == "RssFile:") h.fileMB = kb * 1024 / kMB;
        if (key == "RssShmem:") h.shmemMB = kb * 1024 / kMB;
    }
}

struct StartupResult
{
    bool ok = false;
    std::string error;
    double connectedS = -1;  // spawn of smx run until all five connected, as seen by a StatusWatcher
    std::map<std::string, double> componentConnectedS;
    std::string supervisorSays;  // smx run's own "all 5 components connected in ..." line
    std::vector<HostFigures> hosts;
    HostFigures supervisor;
    double maxCpu = 0;
    double maxRssMB = 0;
    double maxAnonMB = 0;
    std::string sinkReceived;
    bool exited = false;
    int exitCode = -1;
    std::string exitText;
    double stopS = 0;
    int hostsLeft = 0;
};

bool processGone(pid_t pid)
{
    if (kill(pid, 0) != 0) return errno == ESRCH;
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(stat, line);
    auto close = line.rfind(')');
    return close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z';  // zombie
}

StartupResult runStartup(int domain, const Options&, const std::string& tmp)
{
    StartupResult res;
    try {
        const std::string name = fmt::format("bench_startup_{}", getpid());
        const std::string file = tmp + "/startup.yaml";
        const std::vector<std::string> components = {"ticker", "relay1", "relay2", "relay3", "sink"};
        {
            std::ofstream f(file);
            f << "# Generated by smx_bench_transport: Ticker -> Relay -> Relay -> Relay -> Sink, one process each.\n"
              << "scenario: " << name << "\n"
              << "components:\n"
              << "  - {name: ticker, type: Ticker, properties: {rate_hz: 1, payload_bytes: 64}, outputs: {out: /bench/s0}}\n"
              << "  - {name: relay1, type: Relay, inputs: {in: /bench/s0}, outputs: {out: /bench/s1}}\n"
              << "  - {name: relay2, type: Relay, inputs: {in: /bench/s1}, outputs: {out: /bench/s2}}\n"
              << "  - {name: relay3, type: Relay, inputs: {in: /bench/s2}, outputs: {out: /bench/s3}}\n"
              << "  - {name: sink, type: Sink, inputs: {in: /bench/s3}}\n";
        }
        Client participant(domain);
        StatusWatcher watcher(participant);
        // The first "connected" of each component, timed when the watcher receives it.
        std::mutex mutex;
        std::condition_variable cv;
        Clock::time_point t0 = Clock::now();
        const bool debug = std::getenv("SMX_BENCH_DEBUG") != nullptr;
        watcher.onStatus([&](const msg::ComponentStatus& s) {
            if (s.scenario() != name) return;
            std::lock_guard<std::mutex> lock(mutex);
            const double t = seconds(Clock::now() - t0);
            if (debug) std::cerr << fmt::format("[{:.3f} s] {} {} (pid {})\n", t, s.component_name(), s.state(), s.pid());
            if (s.state() == "connected" && res.componentConnectedS.try_emplace(s.component_name(), t).second) cv.notify_all();
        });

        std::unique_ptr<Child> run;
        {
            std::lock_guard<std::mutex> lock(mutex);
            t0 = Clock::now();
        }
        run = spawn("smx run", {SMX_BENCH_SMX_BINARY, "run", file, "--domain", std::to_string(domain)},
                    tmp + "/smx_run.log", SIGTERM);
        {
            std::unique_lock<std::mutex> lock(mutex);
            const auto deadline = Clock::now() + std::chrono::seconds(20);
            while (res.componentConnectedS.size() < components.size()) {
                cv.wait_for(lock, std::chrono::milliseconds(50));
                if (!run->alive()) throw std::runtime_error("smx run " + run->describeExit() + "; its log:\n" + run->logTail());
                if (Clock::now() > deadline) {
                    std::string states;
                    for (const auto& [c, s] : watcher.latest()) {
                        if (s.scenario() == name) states += fmt::format(" {}={}", c, s.state());
                    }
                    throw std::runtime_error("not all five components connected within 20 s:" + states + "\n" + run->logTail());
                }
            }
            res.connectedS = 0;
            for (const auto& [c, t] : res.componentConnectedS) res.connectedS = std::max(res.connectedS, t);
        }

        // Idle: 2 s to settle, then CPU over 5 s and RSS of every host.
        std::this_thread::sleep_for(std::chrono::seconds(2));
        std::map<pid_t, std::string> pids;
        for (const auto& [c, s] : watcher.latest()) {
            if (s.scenario() == name) pids[s.pid()] = s.process();
        }
        std::map<pid_t, ProcessSample> before;
        for (const auto& [pid, process] : pids) before[pid] = sampleProcess(pid);
        ProcessSample supBefore = sampleProcess(run->pid());
        std::this_thread::sleep_for(std::chrono::seconds(5));
        for (const auto& [pid, process] : pids) {
            ProcessSample after = sampleProcess(pid);
            if (!after.valid) throw std::runtime_error(fmt::format("host '{}' (pid {}) is gone", process, pid));
            HostFigures h{process, pid, cpuPercent(before[pid], after), after.rssBytes / kMB};
            rssParts(h);
            res.maxCpu = std::max(res.maxCpu, h.cpu);
            res.maxRssMB = std::max(res.maxRssMB, h.rssMB);
            res.maxAnonMB = std::max(res.maxAnonMB, h.anonMB);
            res.hosts.push_back(h);
        }
        ProcessSample supAfter = sampleProcess(run->pid());
        res.supervisor = {"(smx run)", run->pid(), cpuPercent(supBefore, supAfter), supAfter.rssBytes / kMB};
        rssParts(res.supervisor);
        if (auto all = watcher.latest(); all.count("sink")) res.sinkReceived = metricOf(all.at("sink"), "received");

        // Shutdown.
        Clock::duration took{};
        res.exited = run->stop(SIGINT, std::chrono::seconds(10), &took);
        res.stopS = seconds(took);
        res.exitText = run->describeExit();
        if (res.exited && WIFEXITED(run->status())) res.exitCode = WEXITSTATUS(run->status());
        for (const auto& [pid, process] : pids) res.hostsLeft += !processGone(pid);
        res.supervisorSays = grepLine(run->log(), "components connected in");
        res.ok = true;
    } catch (const std::exception& e) {
        res.error = e.what();
    }
    return res;
}

// ---------------------------------------------------------------------------------------------
// Report.


int runBenchmark(const Options& o)
{
    char tmpl[] = "/tmp/smx_bench.XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error(std::string("mkdtemp: ") + strerror(errno));
    const std::string tmp = tmpl;

    msg::LabeledPointCloud probe;
    fillCloud(probe, o.width, o.height);
    size_t nans = 0;
    for (float f : probe.xyz()) nans += std::isnan(f);
    const double payloadMB = payloadBytes(probe) / kMB;

    std::cout << fmt::format("smx_bench_transport: {}x{} LabeledPointCloud, {:.2f} MB of points ({:.1f} % NaN), "
                             "{} samples after {} warm-up, one at a time; domains {}..{}\n",
                             o.width, o.height, payloadMB, 100.0 * nans / probe.xyz().size(), o.samples, o.warmup,
                             o.domainBase, o.domainBase + 6)
              << std::flush;

    // The default-QoS modes first: loading the smx QoS file makes its participant profile the
    // default one in this process.
    std::vector<ModeResult> modes;
    if (!o.skipRoundTrips) {
        std::cout << "running: raw Fast DDS, default QoS ...\n" << std::flush;
        modes.push_back(runRaw(RawMode::Default, o.domainBase, o, tmp, 5));
        std::cout << "running: raw Fast DDS, default QoS with a reliable reader ...\n" << std::flush;
        modes.push_back(runRaw(RawMode::DefaultReliable, o.domainBase + 1, o, tmp));
        std::cout << "running: raw Fast DDS, smx QoS profile ...\n" << std::flush;
        modes.push_back(runRaw(RawMode::Tuned, o.domainBase + 2, o, tmp));
        std::cout << "running: smx ports, serialized ...\n" << std::flush;
        modes.push_back(runSmx(o.domainBase + 3, o, tmp, false, false));
        std::cout << "running: smx ports, zero-copy ...\n" << std::flush;
        modes.push_back(runSmx(o.domainBase + 5, o, tmp, true, false));
        std::cout << "running: smx ports, zero-copy, no copy (loan, onView) ...\n" << std::flush;
        modes.push_back(runSmx(o.domainBase + 6, o, tmp, true, true));
        unsetenv("SMX_ZERO_COPY");
    }
    StartupResult st;
    if (!o.skipStartup) {
        std::cout << "running: smx run, five processes ...\n" << std::flush;
        st = runStartup(o.domainBase + 4, o, tmp);
    }

    bool failed = false;
    if (!o.skipRoundTrips) {
        const ModeResult& smxMode = modes[3];
        const double smxMedian = smxMode.ok ? median(smxMode.rttMs) : 0;

        std::cout << fmt::format("\nRound trip between two processes, {}x{} LabeledPointCloud ({:.2f} MB); {} samples; "
                                 "one-way = RTT/2\n",
                                 o.width, o.height, payloadMB, o.samples);
        std::cout << fmt::format("  {:<31} {:>10} {:>10} {:>10} {:>10} {:>5} {:>8} {:>16} {:>10}\n", "mode", "RTT median",
                                 "RTT p90", "one-way", "RTT min", "lost", "vs smx", "burst throughput", "delivery");
        for (const ModeResult& m : modes) {
            if (!m.ok) {
                failed = failed || !m.unusable;
                std::cout << fmt::format("  {:<31} {}: {}\n", m.label, m.unusable ? "no delivery" : "could not run", m.error);
                continue;
            }
            const double med = median(m.rttMs);
            std::string burst = "-";
            if (m.burstSent > 0 && m.burstSeconds > 0) {
                const double cps = m.burstReceived / m.burstSeconds;
                burst = fmt::format("{:.0f}/s {:.0f} MB/s", cps, cps * payloadMB);
            }
            const std::string vsSmx = smxMedian > 0 ? fmt::format("{:.2f}x", med / smxMedian) : "-";
            const std::string delivery = m.deliveryMs.empty() ? "-" : fmt::format("{:.3f} ms", median(m.deliveryMs));
            std::cout << fmt::format("  {:<31} {:>7.2f} ms {:>7.2f} ms {:>7.2f} ms {:>7.2f} ms {:>5} {:>8} {:>16} {:>10}\n",
                                     m.label, med, percentile(m.rttMs, 90), med / 2,
                                     *std::min_element(m.rttMs.begin(), m.rttMs.end()), m.lost, vsSmx, burst, delivery);
        }
        std::cout << "  QoS as created:\n";
        for (const ModeResult& m : modes) {
            if (!m.qos.empty()) std::cout << fmt::format("    {}: {}\n", m.label, m.qos);
        }
        for (const ModeResult& m : modes) {
            if (!m.ok) continue;
            if (m.warmupLost) std::cout << fmt::format("  {}: {} warm-up clouds timed out\n", m.label, m.warmupLost);
            if (m.burstSent) {
                std::cout << fmt::format("  {}: burst of {}, {} echoed in {:.3f} s\n", m.label, m.burstSent, m.burstReceived,
                                         m.burstSeconds);
            }
            if (!m.extra.empty()) std::cout << fmt::format("  {}: {}\n", m.label, m.extra);
        }
        std::cout << "  (delivery: median one-way time from the ping's publish() to BenchEcho's callback in the other\n"
                     "   process, header stamps on the one clock of this machine; measured round trips only)\n";
        if (o.burst > 0) {
            std::cout << "  (burst throughput: " << o.burst << " clouds back to back, " << o.window
                      << " in flight, each echoed; clouds/s and MB/s of one direction)\n";
        }

    }

    if (!o.skipStartup) {
        std::cout << "\nsmx run, five components in five processes (Ticker at 1 Hz -> Relay x3 -> Sink)\n";
        if (!st.ok) {
            failed = true;
            std::cout << "  could not run: " << st.error << "\n";
        } else {
            std::vector<std::pair<double, std::string>> byTime;
            for (const auto& [c, t] : st.componentConnectedS) byTime.push_back({t, c});
            std::sort(byTime.begin(), byTime.end());
            std::string order;
            for (const auto& [t, c] : byTime) order += fmt::format("{}{} {:.2f} s", order.empty() ? "" : ", ", c, t);
            std::cout << fmt::format("  all connected {:.2f} s after spawning smx run, as seen by a StatusWatcher ({})\n",
                                     st.connectedS, order);
            if (!st.supervisorSays.empty()) std::cout << "  smx run's own log: \"" << st.supervisorSays << "\"\n";
            std::cout << fmt::format("  idle (CPU over 5 s after 2 s settling; RSS = VmRSS = anon + file + shmem):\n");
            std::cout << fmt::format("    {:<12} {:>7} {:>8} {:>9} {:>9} {:>9} {:>9}\n", "host", "pid", "CPU", "RSS", "anon",
                                     "file", "shmem");
            auto row = [](const HostFigures& h, const std::string& note) {
                std::cout << fmt::format("    {:<12} {:>7} {:>6.2f} % {:>6.1f} MB {:>6.1f} MB {:>6.1f} MB {:>6.1f} MB{}\n",
                                         h.process, h.pid, h.cpu, h.rssMB, h.anonMB, h.fileMB, h.shmemMB, note);
            };
            for (const HostFigures& h : st.hosts) row(h, "");
            std::cout << fmt::format("    {:<12} {:>7} {:>6.2f} % {:>6.1f} MB {:>6.1f} MB\n", "max (hosts)", "", st.maxCpu,
                                     st.maxRssMB, st.maxAnonMB);
            row(st.supervisor, "  (supervisor, not a host)");
            if (!st.sinkReceived.empty()) std::cout << "  sink received " << st.sinkReceived << " ticks meanwhile\n";
            std::cout << fmt::format("  SIGINT to smx run: {} after {:.2f} s; hosts still running afterwards: {}\n",
                                     st.exitText, st.stopS, st.hostsLeft);
        }
    }

    std::cout << "\nTargets\n";
    if (!o.skipRoundTrips) {
        const ModeResult& pureDefault = modes[0];
        const ModeResult& defaultReliable = modes[1];
        const ModeResult& tuned = modes[2];
        const ModeResult& smxMode = modes[3];
        const double smxMedian = smxMode.ok ? median(smxMode.rttMs) : 0;
        if (smxMode.ok && tuned.ok) {
            double r = smxMedian / median(tuned.rttMs);
            std::cout << fmt::format("smx vs raw tuned: {:.2f}x (target <= 1.2x) {}\n", r, passMiss(r <= 1.2));
        } else {
            std::cout << "smx vs raw tuned: not measured ERROR\n";
        }
        // Pure defaults when they deliver at all, else defaults with a reliable reader.
        const ModeResult& def = pureDefault.ok ? pureDefault : defaultReliable;
        if (smxMode.ok && def.ok) {
            double r = median(def.rttMs) / smxMedian;
            std::cout << fmt::format("raw default vs smx: {:.2f}x{} (target >= 5x) {}\n", r,
                                     pureDefault.ok ? "" : " (default QoS + reliable reader; pure defaults delivered nothing)",
                                     passMiss(r >= 5));
        } else {
            std::cout << "raw default vs smx: not measured ERROR\n";
        }
        // Issue 10: the zero-copy path against the serialized one and against raw defaults.
        // Deliveries are one-way times measured at the receiver; raw default's one-way is its RTT/2 (its
        // echo takes and writes back, it has no callback of ours to stamp). The targets are for
        // components that copy nothing (loan, onView); publish(msg) and onMessage's copies beside them.
        const ModeResult& zcCopy = modes[4];
        const ModeResult& zc = modes[5];
        if (zc.ok && !zc.deliveryMs.empty()) {
            const double zcDelivery = median(zc.deliveryMs);
            const bool withCopy = zcCopy.ok && !zcCopy.deliveryMs.empty();
            const double copyDelivery = withCopy ? median(zcCopy.deliveryMs) : 0;
            std::cout << fmt::format("zero-copy delivery median, loan + onView: {:.3f} ms (target <= 2 ms) {}{}\n", zcDelivery,
                                     passMiss(zcDelivery <= 2.0),
                                     withCopy ? fmt::format("  [publish(msg), onMessage: {:.3f} ms]", copyDelivery) : "");
            if (smxMode.ok && !smxMode.deliveryMs.empty()) {
                const double serialized = median(smxMode.deliveryMs);
                const double r = serialized / zcDelivery;
                std::cout << fmt::format("smx serialized vs zero-copy loan + onView, delivery: {:.2f}x (target >= 4x) {}{}\n", r,
                                         passMiss(r >= 4),
                                         withCopy ? fmt::format("  [publish(msg), onMessage: {:.2f}x]", serialized / copyDelivery) : "");
            }
            if (def.ok) {
                const double r = median(def.rttMs) / 2 / zcDelivery;
                std::cout << fmt::format("raw default (RTT/2) vs zero-copy loan + onView delivery: {:.2f}x{} (target >= 30x) {}\n", r,
                                         pureDefault.ok ? "" : " (default QoS + reliable reader)", passMiss(r >= 30));
            }
        } else {
            std::cout << "zero-copy: not measured ERROR\n";
        }
    }
    if (!o.skipStartup) {
        if (st.ok) {
            std::cout << fmt::format("startup to all 5 connected: {:.2f} s (target <= 2 s) {}\n", st.connectedS,
                                     passMiss(st.connectedS <= 2.0));
            std::cout << fmt::format("idle CPU, max per host: {:.2f} % (target < 1 %) {}\n", st.maxCpu, passMiss(st.maxCpu < 1.0));
            std::cout << fmt::format("idle RSS, max per host: {:.1f} MB (target < 40 MB) {}\n", st.maxRssMB,
                                     passMiss(st.maxRssMB < 40.0));
            const bool stopOk = st.exited && st.exitCode == 0 && st.stopS <= 2.0 && st.hostsLeft == 0;
            std::cout << fmt::format("shutdown on SIGINT: {} in {:.2f} s, {} hosts left (target exit 0 within 2 s) {}\n",
                                     st.exitText, st.stopS, st.hostsLeft, passMiss(stopOk));
        } else {
            std::cout << "startup, idle, shutdown: not measured ERROR\n";
        }
    }

    return finishRun(failed, o.keepTemp, tmp, "logs and generated scenarios");
}

}  // namespace
}  // namespace smx::bench

int main(int argc, char** argv)
{
    using namespace smx::bench;
    Options o;
    CLI::App app{"smx_bench_transport: smx ports against raw Fast DDS; startup, idle and shutdown of `smx run`"};
    app.add_option("--samples", o.samples, "measured round trips per mode")->check(CLI::Range(1, 100000));
    app.add_option("--warmup", o.warmup, "round trips before measuring")->check(CLI::Range(0, 100000));
    app.add_flag("--quick", o.quick, "20 samples");
    app.add_option("--width", o.width, "cloud width (default 640)")->check(CLI::Range(1, 8192));
    app.add_option("--height", o.height, "cloud height (default 480)")->check(CLI::Range(1, 8192));
    app.add_option("--domain-base", o.domainBase, "first of the five DDS domains used")->check(CLI::Range(0, 228));
    app.add_option("--burst", o.burst, "clouds in the throughput burst per mode (0: no burst)")->check(CLI::Range(0, 100000));
    app.add_option("--window", o.window, "clouds in flight during the burst")->check(CLI::Range(1, 8));
    app.add_option("--timeout", o.timeoutS, "seconds after which a sample without echo counts as lost");
    app.add_flag("--keep-temp", o.keepTemp, "keep the generated scenarios and the child processes' logs");
    app.add_flag("--skip-startup", o.skipStartup, "only the round trips");
    app.add_flag("--skip-round-trips", o.skipRoundTrips, "only startup, idle and shutdown");
    app.add_option("--role", o.role, "internal: 'echo' runs the echo side of a raw mode")->group("");
    app.add_option("--mode", o.mode, "internal: default|default-reliable|tuned")->group("")->check(CLI::IsMember({"default", "default-reliable", "tuned"}));
    app.add_option("--domain", o.domain, "internal: domain of the echo")->group("");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (o.role == "echo") return runEchoRole(o);
        if (!o.role.empty()) throw std::runtime_error("unknown --role " + o.role);
        if (o.quick && app.count("--samples") == 0) o.samples = 20;
        // For the processes started from here (smx host, smx run): the bench plugin's directory.
        std::string path = SMX_BENCH_PLUGIN_DIR;
        if (const char* old = std::getenv("SMX_PLUGIN_PATH"); old && *old) path += std::string(":") + old;
        setenv("SMX_PLUGIN_PATH", path.c_str(), 1);
        return runBenchmark(o);
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_transport: error: " << e.what() << "\n";
        return 1;
    }
}
