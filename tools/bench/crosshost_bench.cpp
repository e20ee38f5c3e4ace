// smx_bench_crosshost (issue 26, item 2): a VGA cloud stream between two "hosts", that is two
// network namespaces joined by a veth pair, UDP only. In one run, side by side, quiet and under a
// CPU hog (smx_cpu_hog, both cores):
//   - raw Fast DDS, default QoS (pure, and with the reader made RELIABLE);
//   - raw Fast DDS, tuned in code (socket buffers, message size, asynchronous publishing with a
//     flow controller, reliable with short heartbeats and a small history): what smx can control;
//   - smx ports: BenchStreamPing's Output/Input in a Host in one namespace, BenchEcho in `smx host`
//     in the other, over smx's QoS file made UDP only (the namespaces share /dev/shm).
// The echo side always runs in the other namespace as its own process. Clouds go at --rate (5 Hz)
// for --duration seconds after a warm-up; one way = the echo's receive time minus the ping's send
// stamp (both namespaces read the one CLOCK_REALTIME of this machine), RTT/2 beside it. Then one
// PASS/MISS line per target of the issue, for the quiet machine. Exit 0 also on a MISS; non-zero only
// when the benchmark itself could not run.
//
// Internal roles (this binary again, in a namespace): --role raw-ping|raw-echo|smx-ping.
#include "bench_common.h"
#include "bench_process.h"
#include "crosshost_ping.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/host.h>
#include <smx/plugin.h>
#include <smx/scenario.h>
#include <smx/status_watcher.h>

#include <smx/msg/types.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

namespace smx::bench {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPingTopic = "bench/xhost/ping";
constexpr const char* kPongTopic = "bench/xhost/pong";
constexpr const char* kIp = "/usr/sbin/ip";
constexpr const char* kFlowName = "smx_bench_flow";
constexpr double kMB = 1e6;

enum class Variant { Default, DefaultReliable, Tuned, Smx, SmxCompare };
// A variant's name (--variants, --variant, file names) and label (the tables), in the enum's order.
struct VariantText
{
    const char* name;
    const char* label;
};
constexpr VariantText kVariantTexts[] = {{"default", "raw, default QoS"},
                                         {"default-reliable", "raw, default + rel. reader"},
                                         {"tuned", "raw, tuned"},
                                         {"smx", "smx ports"},
                                         {"smx-compare", "smx ports, --compare-qos"}};
const char* variantName(Variant v)
{
    return kVariantTexts[static_cast<size_t>(v)].name;
}
const char* variantLabel(Variant v)
{
    return kVariantTexts[static_cast<size_t>(v)].label;
}
// The variants --variants can name (smx-compare is --compare-qos).
Variant variantFromName(const std::string& s)
{
    for (Variant v : {Variant::Default, Variant::DefaultReliable, Variant::Tuned, Variant::Smx})
        if (s == variantName(v)) return v;
    throw std::runtime_error("unknown variant '" + s + "' (default, default-reliable, tuned, smx)");
}

// The raw tuned variant's settings (all of them are in smx's reach: XML profile fields).
struct Tuning
{
    uint32_t socketBuffer = 4194304; // UDP send and receive buffer, bytes (the kernel caps at net.core.[rw]mem_max)
    uint32_t maxMessage = 65500;     // UDP datagram (and so fragment) size
    bool async = false;              // ASYNCHRONOUS publish mode (measured slower here: README)
    int32_t flowBytes = 0;           // flow controller: bytes per period (0: no limit)
    uint32_t flowPeriodMs = 10;
    double heartbeatMs = 20;   // writer heartbeat period
    double nackResponseMs = 0; // writer's delay before answering a NACK
    double hbResponseMs = 0;   // reader's delay before answering a heartbeat
    int depth = 4;             // KEEP_LAST depth, writer and reader

    std::vector<std::string> args() const
    {
        return {"--tune-buffer",
                std::to_string(socketBuffer),
                "--tune-max-message",
                std::to_string(maxMessage),
                "--tune-async",
                async ? "1" : "0",
                "--tune-flow-bytes",
                std::to_string(flowBytes),
                "--tune-flow-period-ms",
                std::to_string(flowPeriodMs),
                "--tune-heartbeat-ms",
                fmt::format("{}", heartbeatMs),
                "--tune-nack-response-ms",
                fmt::format("{}", nackResponseMs),
                "--tune-hb-response-ms",
                fmt::format("{}", hbResponseMs),
                "--tune-depth",
                std::to_string(depth)};
    }
    std::string describe() const
    {
        std::string flow = !async ? "synchronous publishing"
                           : flowBytes > 0
                               ? fmt::format("asynchronous publishing, flow controller {} kB per {} ms ({:.0f} MB/s)",
                                             flowBytes / 1000, flowPeriodMs, flowBytes / 1e3 / flowPeriodMs)
                               : "asynchronous publishing, no flow limit";
        return fmt::format(
            "UDPv4 only, socket buffers {} kB, max message {} B; {}; reliable, keep last {}, heartbeat {} ms, "
            "nack response {} ms, reader heartbeat response {} ms",
            socketBuffer / 1024, maxMessage, flow, depth, heartbeatMs, nackResponseMs, hbResponseMs);
    }
};

struct Options
{
    double durationS = 20;
    int rounds = 1;
    double warmupS = 2;
    double rateHz = 5;
    double timeoutS = 3;
    uint32_t width = 640;
    uint32_t height = 480;
    int domainBase = 212;
    std::string variants = "default,default-reliable,tuned,smx";
    bool noHog = false;
    bool hogOnly = false;
    std::string hog;
    std::string compareQos; // a second QoS file for the smx ports (a row of its own)
    bool keepTemp = false;
    Tuning tuning;
    // internal roles
    std::string role;
    std::string variant;
    int domain = 0;
    int count = 0;
    std::string out;
    std::string scenario;
};

// ---------------------------------------------------------------------------------------------
// Raw Fast DDS, configured in code (no XML file is loaded in these roles).

struct RawEntities
{
    std::unique_ptr<Client> client;
    std::unique_ptr<AnyWriter> writer;
    std::unique_ptr<AnyReader> reader;  // first to go: its callback uses the writer
    std::string qos;
};

// `writeTopic` / `readTopic`: the ping writes kPingTopic and reads kPongTopic, the echo the other way.
// `onSample` gets every cloud read.
void makeRaw(RawEntities& e, Variant v, const Tuning& t, int domain, const std::string& writeTopic,
             const std::string& readTopic, std::function<void(const msg::LabeledPointCloud&)> onSample)
{
    const bool tuned = v == Variant::Tuned;
    ClientOptions pq; // Fast DDS's defaults
    pq.name = "smx_bench_crosshost raw";
    pq.udpOnly = ClientOptions::Udp{}; // UDP only: the namespaces share /dev/shm
    if (tuned) pq.udpOnly = ClientOptions::Udp{t.socketBuffer, t.socketBuffer, t.maxMessage};
    if (tuned && t.async && t.flowBytes > 0)
        pq.flowController = ClientOptions::FlowController{kFlowName, t.flowBytes, t.flowPeriodMs};
    e.client = std::make_unique<Client>(domain, pq);

    EndpointQos wq(""); // defaults: reliable, keep last 1, synchronous, heartbeat 3 s
    EndpointQos rq(""); // defaults: best effort, keep last 1
    if (v == Variant::DefaultReliable) rq.reliable = true;
    if (tuned) {
        wq.reliable = true;
        wq.keepLast = t.depth;
        wq.memory = EndpointQos::Memory::PreallocatedWithRealloc;
        wq.heartbeatMs = t.heartbeatMs;
        wq.nackResponseMs = t.nackResponseMs;
        if (t.async) {
            wq.asynchronous = true;
            if (t.flowBytes > 0) wq.flowController = kFlowName;
        }
        rq.reliable = true;
        rq.keepLast = t.depth;
        rq.memory = EndpointQos::Memory::PreallocatedWithRealloc;
        rq.heartbeatResponseMs = t.hbResponseMs;
    }
    const auto& type = msg::typeOf<msg::LabeledPointCloud>();
    e.writer = std::make_unique<AnyWriter>(*e.client, writeTopic, type, wq);
    e.reader = std::make_unique<AnyReader>(
        *e.client, readTopic, type,
        [fn = std::move(onSample)](const void* s) { fn(*static_cast<const msg::LabeledPointCloud*>(s)); }, rq);
    // The default QoS: e.g. "reliable, keep last 1".
    e.qos = tuned ? t.describe()
                  : fmt::format("UDPv4 only, Fast DDS's default QoS; writer {}, heartbeat 3 s; reader {}",
                                e.writer->qosSummary(), e.reader->qosSummary());
}

bool matched(const RawEntities& e) { return e.writer->matched() > 0 && e.reader->matched() > 0; }

// --role raw-echo: takes every cloud and writes it back; records each cloud's one-way time.
class RawEchoListener
{
  public:
    AnyWriter* writer = nullptr;
    void onSample(const msg::LabeledPointCloud& sample)
    {
        const int64_t now = msg::nowNs();
        {
            std::lock_guard<std::mutex> lock(mutex_);
            oneWay_.push_back({sample.header().seq(), (now - sample.header().stamp_ns()) * 1e-6});
        }
        if (AnyWriter* w = writerAt_.load()) w->write(&sample);
    }
    void setWriter(AnyWriter* w) { writerAt_ = w; }
    std::vector<std::pair<uint64_t, double>> oneWay()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return oneWay_;
    }

  private:
    std::mutex mutex_;
    std::atomic<AnyWriter*> writerAt_{nullptr};
    std::vector<std::pair<uint64_t, double>> oneWay_;
};

int runRawEcho(const Options& o)
{
    blockStopSignals();
    RawEchoListener listener;
    {
        RawEntities e;
        makeRaw(e, variantFromName(o.variant), o.tuning, o.domain, kPongTopic, kPingTopic,
                [&listener](const msg::LabeledPointCloud& m) { listener.onSample(m); });
        listener.setWriter(e.writer.get());
        std::cout << "raw echo ready: " << e.qos << std::endl;
        waitForStopSignal();
        e.reader.reset();
        listener.setWriter(nullptr);
    }
    std::ostringstream out;
    for (const auto& [seq, ms] : listener.oneWay())
        out << fmt::format("o {} {:.3f}\n", seq, ms);
    std::cout << out.str() << "raw echo done" << std::endl;
    return 0;
}

// The raw ping's reader: when the echo of each cloud (header.seq) arrived.
class RawPongListener
{
  public:
    explicit RawPongListener(size_t n) : arrived_(n) {}
    void onSample(const msg::LabeledPointCloud& sample)
    {
        const auto now = Clock::now();
        const uint64_t seq = sample.header().seq();
        std::lock_guard<std::mutex> lock(mutex_);
        if (seq >= 1 && seq <= arrived_.size() && arrived_[seq - 1] == Clock::time_point{}) {
            arrived_[seq - 1] = now;
            ++count_;
        }
    }
    size_t count()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return count_;
    }
    std::vector<Clock::time_point> arrived()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return arrived_;
    }

  private:
    std::mutex mutex_;
    std::vector<Clock::time_point> arrived_;
    size_t count_ = 0;
};

// Writes the ping's findings for the parent: "s <index> <rtt ms, -1 when no echo>", "w <mean write ms>",
// "q <qos>", "o <index> <one-way ms>", "e <error>".
struct PingOut
{
    std::vector<double> rttMs;
    std::vector<double> oneWayMs; // smx: from BenchEcho's metric, in arrival order
    double writeMs = 0;
    int sent = 0;
    std::string qos, error, note;
};

void writePingOut(const std::string& file, const PingOut& p)
{
    std::ofstream f(file);
    f << "n " << p.sent << "\n";
    for (size_t i = 0; i < p.rttMs.size(); ++i)
        f << fmt::format("s {} {:.3f}\n", i, p.rttMs[i]);
    for (size_t i = 0; i < p.oneWayMs.size(); ++i)
        f << fmt::format("o {} {:.3f}\n", i, p.oneWayMs[i]);
    f << fmt::format("w {:.3f}\n", p.writeMs);
    if (!p.qos.empty()) f << "q " << p.qos << "\n";
    if (!p.note.empty()) f << "x " << p.note << "\n";
    if (!p.error.empty()) f << "e " << p.error << "\n";
}

int runRawPing(const Options& o)
{
    PingOut res;
    const size_t n = static_cast<size_t>(o.count);
    RawPongListener listener(n);
    try {
        RawEntities e;
        makeRaw(e, variantFromName(o.variant), o.tuning, o.domain, kPingTopic, kPongTopic,
                [&listener](const msg::LabeledPointCloud& m) { listener.onSample(m); });
        res.qos = e.qos;
        const auto deadline = Clock::now() + std::chrono::seconds(20);
        while (!matched(e)) {
            if (Clock::now() > deadline) throw std::runtime_error("the echo was not discovered within 20 s");
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        std::this_thread::sleep_for(std::chrono::seconds(1)); // as BenchStreamPing's settle_s

        msg::LabeledPointCloud cloud;
        fillCloud(cloud, o.width, o.height);
        std::vector<Clock::time_point> sentAt(n);
        const auto period = std::chrono::duration<double>(1.0 / o.rateHz);
        const auto start = Clock::now();
        const size_t giveUpAfter = static_cast<size_t>((o.warmupS + 5) * o.rateHz); // clouds without any echo
        double writeMsSum = 0;
        for (size_t i = 0; i < n; ++i) {
            std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(period * double(i)));
            cloud.header().seq(i + 1);
            sentAt[i] = Clock::now();
            cloud.header().stamp_ns(msg::nowNs());
            if (!e.writer->write(&cloud)) throw std::runtime_error("DataWriter::write failed");
            writeMsSum += std::chrono::duration<double, std::milli>(Clock::now() - sentAt[i]).count();
            res.sent = static_cast<int>(i + 1);
            if (i + 1 >= giveUpAfter && listener.count() == 0) {
                res.note = fmt::format("no echo of any of the first {} clouds: given up", i + 1);
                break;
            }
        }
        const auto until = Clock::now() + steadySeconds(o.timeoutS);
        while (listener.count() < static_cast<size_t>(res.sent) && Clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        e.reader.reset();
        const auto arrived = listener.arrived();
        res.rttMs.assign(static_cast<size_t>(res.sent), -1.0);
        for (size_t i = 0; i < static_cast<size_t>(res.sent); ++i)
            if (arrived[i] != Clock::time_point{})
                res.rttMs[i] = std::chrono::duration<double, std::milli>(arrived[i] - sentAt[i]).count();
        res.writeMs = res.sent ? writeMsSum / res.sent : 0;
    } catch (const std::exception& ex) {
        res.error = ex.what();
    }
    writePingOut(o.out, res);
    return 0;
}

// ---------------------------------------------------------------------------------------------
// smx ports: BenchStreamPing in a Host here, BenchEcho in `smx host` in the other namespace.

StreamPingResults* streamPingResults()
{
    return pluginResults<StreamPingResults>(std::string(SMX_BENCH_PLUGIN_DIR) + "/libsmx_bench_crosshost_components.so",
                                            kStreamPingSymbol);
}

// What the ports get from the QoS file: transports of smx_participant, smx_writer and smx_reader.
std::string describeSmxQos(const Client& p)
{
    const Client::ProfileQos w = p.writerProfile(dds::kWriterProfile);
    const Client::ProfileQos r = p.readerProfile(dds::kReaderProfile);
    return fmt::format("{} (smx_qos.xml made UDP only, data sharing off), SMX_ZERO_COPY=off; smx_writer: {}, keep last "
                       "{}, heartbeat {} ms, "
                       "{} publishing; smx_reader: {}, keep last {}",
                       p.userTransportDetails(), w.reliable ? "reliable" : "best effort", w.depth,
                       int64_t(w.heartbeatMs), w.asynchronous ? "asynchronous" : "synchronous",
                       r.reliable ? "reliable" : "best effort", r.depth);
}

int runSmxPing(const Options& o)
{
    PingOut res;
    try {
        for (const std::string& e : loadPlugins({SMX_BENCH_PLUGIN_DIR}))
            throw std::runtime_error("cannot load plugin " + e);
        StreamPingResults* ping = streamPingResults();
        Scenario scenario = loadScenario(o.scenario, Registry::instance());
        Client watcherParticipant(o.domain);
        StatusWatcher watcher(watcherParticipant);
        Host host(scenario, "ping", o.domain);
        host.start();
        if (host.state("ping") == State::Failed) throw std::runtime_error("BenchStreamPing failed in onInit");
        const auto budget = Clock::now() + std::chrono::seconds(30) + steadySeconds(o.count / o.rateHz + o.timeoutS);
        while (!ping->done) {
            if (Clock::now() > budget)
                throw std::runtime_error("BenchStreamPing did not finish in time (echo not matched?)");
            if (host.state("ping") == State::Failed) throw std::runtime_error("BenchStreamPing failed");
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        {
            std::lock_guard<std::mutex> lock(ping->mutex);
            res.rttMs = ping->rttMs;
            res.sent = ping->published;
            res.writeMs = ping->published ? ping->publishMsSum / ping->published : 0;
            if (ping->publishFailed) res.note = "a publish() failed";
        }
        // BenchEcho's one-way times (publish() stamp to its callback), with its status, once a second.
        int received = 0;
        for (double v : res.rttMs)
            received += v >= 0;
        watcher.waitFor(
            [&](const StatusWatcher::Statuses& s) {
                auto it = s.find("echo");
                return it != s.end() && metricOf(it->second, "echoed") == std::to_string(received);
            },
            std::chrono::milliseconds(3000));
        auto all = watcher.latest();
        if (auto it = all.find("echo"); it != all.end()) {
            std::istringstream in(metricOf(it->second, "delivery_ms"));
            for (double v; in >> v;)
                res.oneWayMs.push_back(v);
        }
        res.qos = describeSmxQos(watcherParticipant);
        host.stop();
    } catch (const std::exception& ex) {
        res.error = ex.what();
    }
    writePingOut(o.out, res);
    std::cout.flush();
    std::_Exit(0); // the Host's threads are stopped; skip static destructors of the plugin
}

// ---------------------------------------------------------------------------------------------
// The two namespaces.

int sh(const std::string& cmd)
{
    return std::system((cmd + " > /dev/null 2>&1").c_str());
}

struct Netns
{
    std::string a, b, va, vb;
    bool made = false;
    std::string error;
    std::string make()
    {
        const std::string id = std::to_string(::getpid() % 100000);
        a = "sxhA" + id, b = "sxhB" + id, va = "sxa" + id, vb = "sxb" + id;
        std::vector<std::string> steps = {
            fmt::format("{} netns add {}", kIp, a),
            fmt::format("{} netns add {}", kIp, b),
            fmt::format("{} link add {} type veth peer name {}", kIp, va, vb),
        };
        // Each namespace: its end of the link, its address, lo and the link up, and DDS discovery's
        // multicast (239.255.0.1) routed over the link.
        for (const auto& [ns, dev, address] : {std::tuple{a, va, "10.212.0.1"}, std::tuple{b, vb, "10.212.0.2"}}) {
            steps.push_back(fmt::format("{} link set {} netns {}", kIp, dev, ns));
            steps.push_back(fmt::format("{} -n {} addr add {}/24 dev {}", kIp, ns, address, dev));
            steps.push_back(fmt::format("{} -n {} link set lo up", kIp, ns));
            steps.push_back(fmt::format("{} -n {} link set {} up", kIp, ns, dev));
            steps.push_back(fmt::format("{} -n {} route replace 224.0.0.0/4 dev {}", kIp, ns, dev));
        }
        made = true;
        for (const auto& s : steps)
            if (sh(s) != 0) return "failed: " + s;
        return "";
    }
    void remove()
    {
        if (!made) return;
        sh(fmt::format("{} netns del {}", kIp, a));
        sh(fmt::format("{} netns del {}", kIp, b));
        made = false;
    }
    ~Netns() { remove(); }
    std::vector<std::string> in(const std::string& ns, std::vector<std::string> args,
                                const std::vector<std::string>& env = {}) const
    {
        std::vector<std::string> all = {kIp, "netns", "exec", ns, "/usr/bin/env"};
        all.insert(all.end(), env.begin(), env.end());
        all.insert(all.end(), args.begin(), args.end());
        return all;
    }
};

Netns* g_netns = nullptr;

// SIGINT/SIGTERM to the benchmark: the namespaces go away, the children get SIGTERM (PDEATHSIG).
void watchSignals()
{
    std::thread([] {
        const int sig = waitForStopSignal();
        std::cerr << "smx_bench_crosshost: signal " << sig << ", removing the namespaces" << std::endl;
        if (g_netns) g_netns->remove();
        std::_Exit(130);
    }).detach();
}

// smx's QoS file with UDP only (the namespaces share /dev/shm, so the SHM transport and data sharing
// would carry the clouds past the link), as tests/integration/test_hosts.cpp makes it.
std::string udpOnlyQos(const std::string& dir, const std::string& source, const std::string& name)
{
    std::ifstream in(source);
    if (!in) throw std::runtime_error("cannot read the QoS file " + source);
    std::stringstream ss;
    ss << in.rdbuf();
    std::string x = ss.str();
    auto replaceAll = [&](const std::string& from, const std::string& to) {
        int n = 0;
        for (size_t p = x.find(from); p != std::string::npos; p = x.find(from, p + to.size()), ++n)
            x.replace(p, from.size(), to);
        return n;
    };
    if (replaceAll("<transport_id>smx_shm</transport_id>\n          <transport_id>smx_udp</transport_id>",
                   "<transport_id>smx_udp</transport_id>") != 1)
        throw std::runtime_error("cannot make " + source +
                                 " UDP only (its smx_participant's userTransports are not smx_shm, smx_udp)");
    replaceAll("<kind>AUTOMATIC</kind>", "<kind>OFF</kind>");
    const std::string file = dir + "/" + name;
    std::ofstream(file) << x;
    return file;
}

// ---------------------------------------------------------------------------------------------
// The orchestration and the report.

struct Result
{
    Variant variant = Variant::Default;
    bool hog = false;
    bool ran = false;  // the variant ran (it may still not have delivered)
    std::string error; // could not run
    std::string note;
    std::string qos;
    int sent = 0; // measured clouds sent (after the warm-up)
    int lost = 0; // measured clouds without echo
    int warmupLost = 0;
    std::vector<double> oneWayMs, rttMs; // measured clouds, send order
    double writeMs = 0;
    double hogBusy = 0;      // the hog's share of the CPU meanwhile, % of all cores (from /proc)
    double machineBusy = 0;  // all cores busy meanwhile, % (/proc/stat: everything, this benchmark included)
    std::string foreignHogs; // other smx_cpu_hog processes seen meanwhile (someone else's load)
};

// Busy and total jiffies of all cores (/proc/stat).
std::pair<double, double> cpuJiffies()
{
    std::ifstream in("/proc/stat");
    std::string cpu;
    in >> cpu;
    double v[10] = {}, total = 0;
    for (double& x : v) {
        in >> x;
        total += x;
    }
    return {total - v[3] - v[4], total}; // minus idle and iowait
}

// smx_cpu_hog processes other than `ours`.
std::set<pid_t> foreignHogs(pid_t ours)
{
    std::set<pid_t> out;
    for (const auto& e : fs::directory_iterator("/proc")) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        std::ifstream f(e.path() / "comm");
        std::string comm;
        std::getline(f, comm);
        const pid_t pid = std::stoi(name);
        if (comm == "smx_cpu_hog" && pid != ours) out.insert(pid);
    }
    return out;
}

double cpuTicks(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(in, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream rest(line.substr(close + 2));
    std::string f;
    double ut = 0, st = 0;
    for (int i = 3; i <= 15 && rest >> f; ++i) {
        if (i == 14) ut = std::stod(f);
        if (i == 15) st = std::stod(f);
    }
    return ut + st;
}

Result runVariant(Variant v, bool hogOn, int domain, const Options& o, const Netns& ns, const std::string& tmp,
                  const std::string& smxQos, pid_t hogPid)
{
    Result res;
    res.variant = v;
    res.hog = hogOn;
    const std::string tag = fmt::format("{}_{}", variantName(v), hogOn ? "hog" : "quiet");
    const int warm = static_cast<int>(o.warmupS * o.rateHz);
    const int count = warm + static_cast<int>(o.durationS * o.rateHz);
    const std::string out = tmp + "/ping_" + tag + ".out";
    try {
        std::unique_ptr<Child> echo, ping;
        const std::string d = std::to_string(domain);
        const std::string self = selfExe();
        if (v == Variant::Smx || v == Variant::SmxCompare) {
            const std::string file = tmp + "/crosshost_" + tag + ".yaml";
            std::ofstream(file)
                << "# Generated by smx_bench_crosshost: BenchStreamPing in namespace A, BenchEcho in B.\n"
                << "scenario: bench_crosshost_" << getpid() << "\n"
                << "domain: " << domain << "\n"
                << "components:\n"
                << "  - name: ping\n    type: BenchStreamPing\n    process: ping\n"
                << "    properties: {rate_hz: " << o.rateHz << ", count: " << count << ", width: " << o.width
                << ", height: " << o.height << ", settle_s: 1.0, timeout_s: " << o.timeoutS << "}\n"
                << "    inputs: {in: /bench/xhost/pong}\n    outputs: {out: /bench/xhost/ping}\n"
                << "  - name: echo\n    type: BenchEcho\n    process: echo\n"
                << "    inputs: {in: /bench/xhost/ping}\n    outputs: {out: /bench/xhost/pong}\n";
            const std::vector<std::string> env = {"SMX_QOS_FILE=" + smxQos, "SMX_ZERO_COPY=off",
                                                  std::string("SMX_PLUGIN_PATH=") + SMX_BENCH_PLUGIN_DIR};
            echo = spawn("echo",
                         ns.in(ns.b,
                               {SMX_BENCH_SMX_BINARY, "host", "--scenario", file, "--process", "echo", "--domain", d},
                               env),
                         tmp + "/echo_" + tag + ".log", SIGTERM);
            ping = spawn("ping",
                         ns.in(ns.a,
                               {self, "--role", "smx-ping", "--scenario", file, "--domain", d, "--rate",
                                fmt::format("{}", o.rateHz), "--count", std::to_string(count), "--timeout",
                                fmt::format("{}", o.timeoutS), "--out", out},
                               env),
                         tmp + "/ping_" + tag + ".log", SIGTERM);
        } else {
            std::vector<std::string> common = {"--variant", variantName(v), "--domain", d};
            for (const auto& a : o.tuning.args())
                common.push_back(a);
            std::vector<std::string> echoArgs = {self, "--role", "raw-echo"};
            echoArgs.insert(echoArgs.end(), common.begin(), common.end());
            echo = spawn("echo", ns.in(ns.b, echoArgs), tmp + "/echo_" + tag + ".log", SIGTERM);
            std::vector<std::string> pingArgs = {self,
                                                 "--role",
                                                 "raw-ping",
                                                 "--count",
                                                 std::to_string(count),
                                                 "--rate",
                                                 fmt::format("{}", o.rateHz),
                                                 "--warmup",
                                                 fmt::format("{}", o.warmupS),
                                                 "--timeout",
                                                 fmt::format("{}", o.timeoutS),
                                                 "--width",
                                                 std::to_string(o.width),
                                                 "--height",
                                                 std::to_string(o.height),
                                                 "--out",
                                                 out};
            pingArgs.insert(pingArgs.end(), common.begin(), common.end());
            ping = spawn("ping", ns.in(ns.a, pingArgs), tmp + "/ping_" + tag + ".log", SIGTERM);
        }
        const double hog0 = hogPid > 0 ? cpuTicks(hogPid) : 0;
        const auto cpu0 = cpuJiffies();
        std::set<pid_t> others = foreignHogs(hogPid);
        const auto t0 = Clock::now();
        const auto budget = std::chrono::duration<double>(40 + count / o.rateHz + 2 * o.timeoutS);
        for (int polls = 0; ping->alive(); ++polls) {
            if (polls % 20 == 0)
                for (pid_t p : foreignHogs(hogPid))
                    others.insert(p);
            if (Clock::now() - t0 > budget)
                throw std::runtime_error("the ping process did not finish in time; its log:\n" + ping->logTail());
            if (!echo->alive())
                throw std::runtime_error("the echo process " + echo->describeExit() + "; its log:\n" + echo->logTail());
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        const auto cpu1 = cpuJiffies();
        if (cpu1.second > cpu0.second) res.machineBusy = 100 * (cpu1.first - cpu0.first) / (cpu1.second - cpu0.second);
        for (pid_t p : others)
            res.foreignHogs += (res.foreignHogs.empty() ? "" : ", ") + std::to_string(p);
        if (hogPid > 0)
            res.hogBusy = (cpuTicks(hogPid) - hog0) / sysconf(_SC_CLK_TCK) / seconds(Clock::now() - t0) /
                          std::thread::hardware_concurrency() * 100;
        if (!WIFEXITED(ping->status()) || WEXITSTATUS(ping->status()) != 0)
            throw std::runtime_error("the ping process " + ping->describeExit() + "; its log:\n" + ping->logTail());
        echo->stop(SIGTERM, std::chrono::seconds(5));

        // The ping's findings, and for raw the echo's one-way times.
        std::ifstream f(out);
        if (!f) throw std::runtime_error("no results from the ping process; its log:\n" + ping->logTail());
        std::vector<double> rtt;
        std::map<int64_t, double> oneWay; // raw: by seq (1-based); smx: by arrival index (0-based)
        for (std::string line; std::getline(f, line);) {
            if (line.size() < 2) continue;
            std::istringstream ls(line.substr(2));
            switch (line[0]) {
            case 's': {
                size_t i;
                double ms;
                ls >> i >> ms;
                rtt.push_back(ms);
                break;
            }
            case 'o': {
                int64_t i;
                double ms;
                ls >> i >> ms;
                oneWay[i] = ms;
                break;
            }
            case 'w':
                ls >> res.writeMs;
                break;
            case 'q':
                res.qos = line.substr(2);
                break;
            case 'x':
                res.note = line.substr(2);
                break;
            case 'e':
                res.error = line.substr(2);
                break;
            default:
                break;
            }
        }
        if (!res.error.empty())
            throw std::runtime_error(res.error + "\n  ping log:\n" + ping->logTail() + "  echo log:\n" +
                                     echo->logTail());
        if (v == Variant::Default || v == Variant::DefaultReliable || v == Variant::Tuned) {
            std::ifstream el(echo->log());
            for (std::string line; std::getline(el, line);) {
                if (line.rfind("o ", 0) != 0) continue;
                std::istringstream ls(line.substr(2));
                int64_t seq;
                double ms;
                if (ls >> seq >> ms) oneWay[seq - 1] = ms; // to 0-based
            }
        }
        for (size_t i = 0; i < rtt.size(); ++i) {
            const bool measured = static_cast<int>(i) >= warm;
            if (rtt[i] < 0) {
                (measured ? res.lost : res.warmupLost)++;
            }
            if (!measured) continue;
            ++res.sent;
            if (rtt[i] >= 0) res.rttMs.push_back(rtt[i]);
            if (auto it = oneWay.find(static_cast<int64_t>(i)); it != oneWay.end()) res.oneWayMs.push_back(it->second);
        }
        if (static_cast<int>(rtt.size()) < count && res.note.empty())
            res.note = fmt::format("{} of {} clouds sent", rtt.size(), count);
        res.ran = true;
    } catch (const std::exception& e) {
        res.error = e.what();
    }
    return res;
}

// Median of the last 20 % over the median of the first 20 % (send order).
double growth(const std::vector<double>& v)
{
    if (v.size() < 10) return 0;
    const size_t k = v.size() / 5;
    return median(std::vector<double>(v.end() - static_cast<std::ptrdiff_t>(k), v.end())) /
           median(std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k)));
}

int runBenchmark(const Options& o)
{
    if (::geteuid() != 0 || !fs::exists(kIp))
        throw std::runtime_error("needs root and iproute2 (/usr/sbin/ip) for the namespaces");
    std::vector<Variant> variants;
    for (std::string s, list = o.variants; !list.empty();) {
        const size_t c = list.find(',');
        s = list.substr(0, c);
        list = c == std::string::npos ? "" : list.substr(c + 1);
        if (!s.empty()) variants.push_back(variantFromName(s));
    }
    std::string hog = o.hog;
    if (hog.empty()) hog = SMX_BENCH_CPU_HOG;
    if (hog.empty() || !fs::exists(hog)) hog = (fs::path(selfExe()).parent_path() / "smx_cpu_hog").string();
    const bool hogAvailable = fs::exists(hog);

    char tmpl[] = "/tmp/smx_bench_crosshost.XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error(std::string("mkdtemp: ") + strerror(errno));
    const std::string tmp = tmpl;
    const std::string smxQos = udpOnlyQos(tmp, dds::qosFile(), "smx_qos_udp.xml");
    const std::string compareQos = o.compareQos.empty() ? "" : udpOnlyQos(tmp, o.compareQos, "compare_qos_udp.xml");
    if (!o.compareQos.empty()) {
        auto it = std::find(variants.begin(), variants.end(), Variant::Smx);
        variants.insert(it == variants.end() ? variants.end() : it + 1, Variant::SmxCompare);
    }

    Netns ns;
    g_netns = &ns;
    if (std::string err = ns.make(); !err.empty())
        throw std::runtime_error("cannot make the namespaces and the veth pair: " + err);

    msg::LabeledPointCloud probe;
    fillCloud(probe, o.width, o.height);
    const double payloadMB = payloadBytes(probe) / kMB;
    std::cout
        << fmt::format(
               "smx_bench_crosshost: {}x{} LabeledPointCloud ({:.2f} MB of points) at {} Hz, {} s per variant{} after "
               "{} s warm-up; namespaces {} (10.212.0.1) and {} (10.212.0.2) over veth, MTU 1500, UDP only; "
               "net.core.rmem_max {} B\n",
               o.width, o.height, payloadMB, o.rateHz, o.durationS,
               o.rounds > 1 ? fmt::format(" in {} rounds taken in turn", o.rounds) : "", o.warmupS, ns.a, ns.b,
               [] {
                   std::ifstream f("/proc/sys/net/core/rmem_max");
                   std::string s;
                   f >> s;
                   return s;
               }())
        << std::flush;

    auto loadavg = [] {
        std::ifstream f("/proc/loadavg");
        std::string a, b, c;
        f >> a >> b >> c;
        return a + " " + b + " " + c;
    };
    const std::string loadBefore = loadavg();
    std::vector<Result> results;
    int domain = 0;
    // --rounds N: every variant N times, in turn, each for duration / N, so that a change of the
    // machine's load meets all of them alike; the rounds of a variant are merged.
    Options round = o;
    round.durationS = o.durationS / o.rounds;
    auto runAll = [&](bool hogOn, pid_t hogPid) {
        const size_t first = results.size();
        for (int k = 0; k < o.rounds; ++k) {
            for (size_t i = 0; i < variants.size(); ++i) {
                const Variant v = variants[i];
                std::cout << fmt::format("running: {}{}{} ...\n", variantLabel(v),
                                         hogOn ? ", under the CPU hog" : ", quiet",
                                         o.rounds > 1 ? fmt::format(", round {} of {}", k + 1, o.rounds) : "")
                          << std::flush;
                Result r = runVariant(v, hogOn, o.domainBase + (domain++ % 16), round, ns, tmp,
                                      v == Variant::SmxCompare ? compareQos : smxQos, hogPid);
                if (!r.error.empty()) std::cout << "  could not run: " << r.error << "\n" << std::flush;
                if (k == 0) {
                    results.push_back(std::move(r));
                    continue;
                }
                Result& m = results[first + i];
                if (!r.ran) {
                    m.ran = false;
                    m.error = r.error;
                    continue;
                }
                m.oneWayMs.insert(m.oneWayMs.end(), r.oneWayMs.begin(), r.oneWayMs.end());
                m.rttMs.insert(m.rttMs.end(), r.rttMs.begin(), r.rttMs.end());
                m.writeMs = (m.writeMs * k + r.writeMs) / (k + 1);
                m.machineBusy = (m.machineBusy * k + r.machineBusy) / (k + 1);
                m.hogBusy = (m.hogBusy * k + r.hogBusy) / (k + 1);
                m.sent += r.sent;
                m.lost += r.lost;
                m.warmupLost += r.warmupLost;
                if (!r.foreignHogs.empty()) m.foreignHogs += (m.foreignHogs.empty() ? "" : ", ") + r.foreignHogs;
                if (!r.note.empty() && m.note.find(r.note) == std::string::npos)
                    m.note += (m.note.empty() ? "" : "; ") + r.note;
            }
        }
    };
    if (!o.hogOnly) runAll(false, 0);
    std::string hogNote;
    if (!o.noHog) {
        if (!hogAvailable) {
            hogNote = "not run: no smx_cpu_hog at " + hog + " (build it, or --hog PATH)";
        } else {
            const unsigned cores = std::thread::hardware_concurrency();
            auto hogChild = spawn("cpu hog", {hog, "--threads", std::to_string(cores), "--seconds", "0"},
                                  tmp + "/cpu_hog.log", SIGTERM);
            std::this_thread::sleep_for(std::chrono::milliseconds(500));
            hogNote = fmt::format("{} --threads {} (pid {})", hog, cores, hogChild->pid());
            runAll(true, hogChild->pid());
            hogChild->stop(SIGTERM, std::chrono::seconds(3));
        }
    }
    ns.remove();
    g_netns = nullptr;
    const std::string loadAfter = loadavg();

    bool failed = false;
    std::cout << fmt::format(
        "\nVGA cloud between two network namespaces, {} Hz; one way = echo's receive time - ping's send stamp "
        "(one clock); {} s measured per variant{}\n",
        o.rateHz, o.durationS, o.rounds > 1 ? fmt::format(" ({} rounds merged)", o.rounds) : "");
    std::cout << fmt::format("  {:<28} {:<6} {:>7} {:>8} {:>8} {:>8} {:>9} {:>8} {:>5} {:>7} {:>8}\n", "variant",
                             "load", "clouds", "1-way md", "1-way 90", "1-way mx", "RTT/2 md", "RTT mx", "lost",
                             "growth", "write");
    for (const Result& r : results) {
        const std::string load = r.hog ? "hog" : "quiet";
        if (!r.ran) {
            failed = true;
            std::cout << fmt::format("  {:<28} {:<6} could not run (see above)\n", variantLabel(r.variant), load);
            continue;
        }
        if (r.rttMs.empty()) {
            std::cout << fmt::format("  {:<28} {:<6} no delivery: {}\n", variantLabel(r.variant), load,
                                     r.note.empty() ? fmt::format("none of {} clouds came back", r.sent) : r.note);
            continue;
        }
        const auto& ow = r.oneWayMs;
        const double g = growth(ow);
        std::cout << fmt::format(
            "  {:<28} {:<6} {:>7} {:>8.2f} {:>8.2f} {:>8.2f} {:>9.2f} {:>8.2f} {:>5} {:>7} {:>5.2f} ms\n",
            variantLabel(r.variant), load, fmt::format("{}/{}", r.rttMs.size(), r.sent), median(ow), percentile(ow, 90),
            ow.empty() ? 0.0 : *std::max_element(ow.begin(), ow.end()), median(r.rttMs) / 2,
            *std::max_element(r.rttMs.begin(), r.rttMs.end()), r.lost,
            g > 0 ? fmt::format("{:.2f}x", g) : std::string("-"), r.writeMs);
    }
    std::cout << "  (ms; clouds: echoed/sent after the warm-up; growth: one-way median of the last 20 % / first 20 % "
                 "(- under 10 clouds); "
                 "write: mean time in write()/publish())\n";
    std::cout << "  QoS:\n";
    std::map<Variant, bool> shown;
    for (const Result& r : results)
        if (!r.qos.empty() && !shown[r.variant]) {
            shown[r.variant] = true;
            const std::string file = r.variant == Variant::Smx          ? dds::qosFile() + ": "
                                     : r.variant == Variant::SmxCompare ? o.compareQos + ": "
                                                                        : "";
            std::cout << fmt::format("    {}: {}{}\n", variantLabel(r.variant), file, r.qos);
        }
    for (const Result& r : results)
        if (r.ran && !r.note.empty() && !r.rttMs.empty())
            std::cout << fmt::format("  {} ({}): {}\n", variantLabel(r.variant), r.hog ? "hog" : "quiet", r.note);
    for (const Result& r : results)
        if (r.ran && r.warmupLost)
            std::cout << fmt::format("  {} ({}): {} warm-up clouds without echo\n", variantLabel(r.variant),
                                     r.hog ? "hog" : "quiet", r.warmupLost);
    std::cout << fmt::format(
        "  load average (1, 5, 15 min) before the run: {}; after: {} (other processes on this machine)\n", loadBefore,
        loadAfter);
    std::cout << "  all cores busy during each variant (/proc/stat; this benchmark's own processes and hog included):";
    for (const Result& r : results)
        if (r.ran)
            std::cout << fmt::format("{} {} {} {:.0f} %", &r == &results.front() ? "" : ",", variantName(r.variant),
                                     r.hog ? "hog" : "quiet", r.machineBusy);
    std::cout << "\n";
    for (const Result& r : results)
        if (!r.foreignHogs.empty())
            std::cout << fmt::format("  WARNING: someone else's smx_cpu_hog ran during {} ({}): pid {}\n",
                                     variantLabel(r.variant), r.hog ? "hog" : "quiet", r.foreignHogs);
    if (!o.noHog) {
        std::cout << "  CPU hog: " << hogNote << "\n";
        for (const Result& r : results)
            if (r.hog && r.ran)
                std::cout << fmt::format("    during {}: the hog had {:.0f} % of all cores\n", variantLabel(r.variant),
                                         r.hogBusy);
    }

    // Targets, on the quiet machine.
    auto find = [&](Variant v, bool hogOn) -> const Result* {
        for (const Result& r : results)
            if (r.variant == v && r.hog == hogOn && r.ran && !r.rttMs.empty() && !r.oneWayMs.empty()) return &r;
        return nullptr;
    };
    std::cout << "\nTargets (quiet machine)\n";
    const Result* smxQ = find(Variant::Smx, false);
    const Result* tunedQ = find(Variant::Tuned, false);
    if (smxQ && tunedQ) {
        const double r = median(smxQ->oneWayMs) / median(tunedQ->oneWayMs);
        const double rr = median(smxQ->rttMs) / median(tunedQ->rttMs);
        std::cout << fmt::format(
            "smx vs raw tuned, one-way median: {:.2f} / {:.2f} ms = {:.2f}x (target <= 1.2x) {}  [RTT: {:.2f}x]\n",
            median(smxQ->oneWayMs), median(tunedQ->oneWayMs), r, passMiss(r <= 1.2), rr);
    } else {
        std::cout << "smx vs raw tuned: not measured (a variant was left out or did not deliver) MISS\n";
    }
    if (smxQ) {
        const double m = median(smxQ->oneWayMs);
        std::cout << fmt::format(
            "smx VGA at {} Hz, one-way median: {:.2f} ms (p90 {:.2f}, max {:.2f}; target <= 60 ms) {}\n", o.rateHz, m,
            percentile(smxQ->oneWayMs, 90), *std::max_element(smxQ->oneWayMs.begin(), smxQ->oneWayMs.end()),
            passMiss(m <= 60));
        const double g = growth(smxQ->oneWayMs);
        const size_t k = smxQ->oneWayMs.size() / 5;
        std::cout << fmt::format(
            "smx no latency growth over {} s: last 20 % median {:.2f} ms / first 20 % median {:.2f} ms = {:.2f}x "
            "(target <= 1.2x){} {}\n",
            o.durationS, median({smxQ->oneWayMs.end() - static_cast<std::ptrdiff_t>(k), smxQ->oneWayMs.end()}),
            median({smxQ->oneWayMs.begin(), smxQ->oneWayMs.begin() + static_cast<std::ptrdiff_t>(k)}), g,
            o.rounds > 1        ? fmt::format("; {} rounds: first and last 20 % of their clouds, not one stream; "
                                                     "the issue's 2 minutes: --duration 120 --rounds 1",
                                              o.rounds)
            : o.durationS < 120 ? "; the issue's 2 minutes: --duration 120"
                                : "",
            passMiss(g > 0 && g <= 1.2));
        std::cout << fmt::format("smx lost: {} of {} clouds (target 0) {}\n", smxQ->lost, smxQ->sent,
                                 passMiss(smxQ->lost == 0));
    } else {
        std::cout << "smx ports: not measured MISS\n";
    }
    if (const Result* smxH = find(Variant::Smx, true)) {
        std::cout << fmt::format("(under the CPU hog, no target: smx one-way median {:.2f} ms, p90 {:.2f}, lost {}",
                                 median(smxH->oneWayMs), percentile(smxH->oneWayMs, 90), smxH->lost);
        if (const Result* tunedH = find(Variant::Tuned, true))
            std::cout << fmt::format("; raw tuned {:.2f} ms, smx / raw tuned {:.2f}x", median(tunedH->oneWayMs),
                                     median(smxH->oneWayMs) / median(tunedH->oneWayMs));
        std::cout << ")\n";
    }

    return finishRun(failed, o.keepTemp, tmp, "logs");
}

} // namespace
} // namespace smx::bench

int main(int argc, char** argv)
{
    using namespace smx::bench;
    Options o;
    CLI::App app{
        "smx_bench_crosshost: a VGA cloud stream between two network namespaces, raw Fast DDS against smx ports"};
    app.add_option("--rounds", o.rounds, "run the variants in turn this many times, each for duration / rounds")
        ->check(CLI::Range(1, 100));
    app.add_option("--duration", o.durationS, "seconds measured per variant (after the warm-up)")
        ->check(CLI::Range(1.0, 3600.0));
    app.add_option("--warmup", o.warmupS, "seconds of clouds before measuring")->check(CLI::Range(0.0, 600.0));
    app.add_option("--rate", o.rateHz, "clouds per second")->check(CLI::Range(0.1, 100.0));
    app.add_option("--timeout", o.timeoutS, "seconds to wait for the last echoes")->check(CLI::Range(0.1, 60.0));
    app.add_option("--width", o.width, "cloud width")->check(CLI::Range(1, 8192));
    app.add_option("--height", o.height, "cloud height")->check(CLI::Range(1, 8192));
    app.add_option("--domain-base", o.domainBase, "first DDS domain (one per variant and load)")
        ->check(CLI::Range(0, 220));
    app.add_option("--variants", o.variants, "comma-separated: default,default-reliable,tuned,smx");
    app.add_flag("--no-hog", o.noHog, "quiet runs only");
    app.add_flag("--hog-only", o.hogOnly, "runs under the CPU hog only");
    app.add_option("--hog", o.hog, "the CPU hog program (default: smx_cpu_hog of this build)");
    app.add_option("--compare-qos", o.compareQos, "also run the smx ports with this QoS file (a row of its own)")
        ->check(CLI::ExistingFile);
    app.add_flag("--keep-temp", o.keepTemp, "keep the logs and generated files");
    Tuning& t = o.tuning;
    app.add_option("--tune-buffer", t.socketBuffer, "raw tuned: UDP socket buffers, bytes");
    app.add_option("--tune-max-message", t.maxMessage, "raw tuned: max UDP message (fragment) size, bytes");
    app.add_option("--tune-async", t.async, "raw tuned: 1 asynchronous publish mode, 0 synchronous");
    app.add_option("--tune-flow-bytes", t.flowBytes, "raw tuned: flow controller bytes per period (0: none)");
    app.add_option("--tune-flow-period-ms", t.flowPeriodMs, "raw tuned: flow controller period, ms");
    app.add_option("--tune-heartbeat-ms", t.heartbeatMs, "raw tuned: writer heartbeat period, ms");
    app.add_option("--tune-nack-response-ms", t.nackResponseMs, "raw tuned: writer NACK response delay, ms");
    app.add_option("--tune-hb-response-ms", t.hbResponseMs, "raw tuned: reader heartbeat response delay, ms");
    app.add_option("--tune-depth", t.depth, "raw tuned: KEEP_LAST depth")->check(CLI::Range(1, 1000));
    app.add_option("--role", o.role, "internal: raw-ping, raw-echo, smx-ping")->group("");
    app.add_option("--variant", o.variant, "internal")->group("");
    app.add_option("--domain", o.domain, "internal")->group("");
    app.add_option("--count", o.count, "internal")->group("");
    app.add_option("--out", o.out, "internal")->group("");
    app.add_option("--scenario", o.scenario, "internal")->group("");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (o.role == "raw-echo") return runRawEcho(o);
        if (o.role == "raw-ping") return runRawPing(o);
        if (o.role == "smx-ping") return runSmxPing(o);
        if (!o.role.empty()) throw std::runtime_error("unknown --role " + o.role);
        // SIGINT/SIGTERM handled by a thread of ours (the namespaces are removed); children unblock them.
        smx::blockStopSignals();
        watchSignals();
        return runBenchmark(o);
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_crosshost: error: " << e.what() << "\n";
        return 1;
    }
}
