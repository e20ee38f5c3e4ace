// smx_bench_zero_copy (issue 10, first step): one-way delivery of a VGA labeled cloud between two
// processes on this machine, three ways in one run:
//   zero-copy   PlainLabeledCloudVga (idl/PlainCloud.idl, a plain type), data sharing ON, the writer
//               fills a loaned sample, the reader takes it with a loan (no serialization, no copy)
//   serialized  LabeledPointCloud with smx's participant, writer and reader profiles (SHM transport)
//   defaults    LabeledPointCloud with Fast DDS's default participant and writer, the reader RELIABLE
//               (its default BEST_EFFORT loses every multi-fragment VGA cloud: tools/bench/README.md)
// The writer (this process) stamps CLOCK_MONOTONIC just before write(); the reader (a child process,
// `--role reader`) takes the sample and measures now − stamp: the delivery, with the reader's
// deserialization where there is one. Paced at --rate, so samples do not queue. Reports the median,
// p90 and minimum per way and the ratios against the targets; does not assert.
// This measures Fast DDS itself; smx's ports choosing the path is the next step of issue 10.
#include "bench_process.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/msg/type_support.h>
#include <smx/msg/types.h>

#include <PlainCloudPubSubTypes.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <regex>

using namespace smx::bench;

namespace {

constexpr uint32_t kWidth = 640, kHeight = 480, kPoints = kWidth * kHeight;
const std::vector<std::string> kModes = {"zero-copy", "serialized", "defaults"};

struct Options
{
    int samples = 100;
    int warmup = 10;
    double rate = 20;
    int domain = 186;
    std::string role = "writer";
    std::string mode;
};

int64_t monotonicNs()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

// The cloud every way sends: a slanted plane with a label per quadrant (content does not matter for
// delivery, but every byte is written).
void fillCloud(float* xyz, uint8_t* rgb, uint32_t* labels)
{
    for (uint32_t v = 0; v < kHeight; ++v) {
        for (uint32_t u = 0; u < kWidth; ++u) {
            const uint32_t i = v * kWidth + u;
            const float z = 1.0f + 0.001f * v;
            xyz[3 * i] = (u - 319.5f) / 525.0f * z;
            xyz[3 * i + 1] = (v - 239.5f) / 525.0f * z;
            xyz[3 * i + 2] = z;
            rgb[3 * i] = static_cast<uint8_t>(u);
            rgb[3 * i + 1] = static_cast<uint8_t>(v);
            rgb[3 * i + 2] = 128;
            labels[i] = 1 + (u >= kWidth / 2) + 2 * (v >= kHeight / 2);
        }
    }
}

// Reliable, keep last 4, volatile, data sharing on (ON, not AUTOMATIC: creating the writer or reader
// fails rather than falling back silently), preallocated history.
smx::EndpointQos zeroCopyQos()
{
    smx::EndpointQos q("");
    q.reliable = true;
    q.keepLast = 4;
    q.transientLocal = false;
    q.dataSharing = true;
    q.memory = smx::EndpointQos::Memory::Preallocated;
    return q;
}

// The plain VGA labeled cloud of the zero-copy path as a MessageType (no smx Header).
const smx::msg::MessageType& plainCloudType()
{
    using Plain = smx::msg::PlainLabeledCloudVga;
    static const smx::msg::MessageType t = [] {
        smx::msg::MessageType m = smx::msg::foreignType<smx::msg::PlainLabeledCloudVgaPubSubType>();
        m.create = []() -> void* { return new Plain(); };
        m.destroy = [](void* p) { delete static_cast<Plain*>(p); };
        return m;
    }();
    return t;
}

// The reader side of one way: takes samples, prints "result <mode> ..." and exits.
class Reader
{
  public:
    Reader(const Options& o) : o_(o), total_(static_cast<size_t>(o.samples + o.warmup)) {}

    void onSample(const void* sample)
    {
        const int64_t now = monotonicNs();
        if (o_.mode == "zero-copy") {
            const auto& s = *static_cast<const smx::msg::PlainLabeledCloudVga*>(sample);
            // The data is there, not only the notification: the last label is the fourth quadrant's.
            record(now - s.header().stamp_ns(), s.labels()[kPoints - 1] == 4 && s.width() == kWidth);
            return;
        }
        const auto& cloud = *static_cast<const smx::msg::LabeledPointCloud*>(sample);
        record(now - cloud.header().stamp_ns(),
               cloud.labels().size() == kPoints && cloud.labels().back() == 4 && cloud.width() == kWidth);
    }

    void onMatched(int current)
    {
        if (current > 0) std::cout << "matched\n" << std::flush;
    }

    bool done()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return ms_.size() >= total_;
    }

    void report()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        std::vector<double> measured(ms_.begin() + std::min(ms_.size(), static_cast<size_t>(o_.warmup)), ms_.end());
        if (measured.empty()) {
            std::cout << fmt::format("result {} n=0\n", o_.mode);
            return;
        }
        std::cout << fmt::format("result {} n={} median={:.3f} p90={:.3f} min={:.3f} valid={}\n", o_.mode,
                                 measured.size(), median(measured), percentile(measured, 90),
                                 *std::min_element(measured.begin(), measured.end()), valid_)
                  << std::flush;
    }

  private:
    void record(int64_t ns, bool valid)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        ms_.push_back(ns * 1e-6);
        if (ms_.size() > static_cast<size_t>(o_.warmup)) valid_ += valid;  // of the measured ones
    }

    const Options& o_;
    size_t total_;
    std::mutex mutex_;
    std::vector<double> ms_;
    size_t valid_ = 0;
};

// The participant of a way: "defaults" Fast DDS's own defaults (builtin transports), not the factory's
// default, which smx's QoS file replaces once another way of this process has loaded it.
std::unique_ptr<smx::Client> makeClient(const std::string& mode, int domain)
{
    smx::ClientOptions c;
    if (mode == "defaults") c.profile = smx::dds::kFastDdsOwnParticipantQos;
    return std::make_unique<smx::Client>(domain, c);
}

const smx::msg::MessageType& typeOf(const std::string& mode)
{
    return mode == "zero-copy" ? plainCloudType() : smx::msg::typeOf<smx::msg::LabeledPointCloud>();
}

std::string topicOf(const std::string& mode) { return mode == "zero-copy" ? "/bench/zero_copy" : "/bench/" + mode; }

std::unique_ptr<smx::AnyReader> makeReader(smx::Client& c, const std::string& mode, Reader& listener)
{
    smx::EndpointQos q;
    if (mode == "zero-copy") {
        q = zeroCopyQos();
        q.loans = true;
    } else if (mode == "serialized") {
        q = smx::EndpointQos(smx::dds::kReaderProfile);
    } else {
        q = smx::EndpointQos("");  // Fast DDS's defaults, but RELIABLE
        q.reliable = true;
    }
    return std::make_unique<smx::AnyReader>(
        c, topicOf(mode), typeOf(mode), [&listener](const void* s) { listener.onSample(s); }, q,
        [&listener](int n) { listener.onMatched(n); });
}

std::unique_ptr<smx::AnyWriter> makeWriter(smx::Client& c, const std::string& mode)
{
    const smx::EndpointQos q = mode == "zero-copy"    ? zeroCopyQos()
                               : mode == "serialized" ? smx::EndpointQos(smx::dds::kWriterProfile)
                                                      : smx::EndpointQos("");
    return std::make_unique<smx::AnyWriter>(c, topicOf(mode), typeOf(mode), q);
}

int runReader(const Options& o)
{
    auto client = makeClient(o.mode, o.domain);
    Reader listener(o);
    std::unique_ptr<smx::AnyReader> r;
    try {
        r = makeReader(*client, o.mode, listener);
    } catch (const std::exception&) {
        std::cout << "result " << o.mode << " error: cannot create the reader\n";
        return 1;
    }
    const auto limit = Clock::now() + std::chrono::duration<double>(15 + (o.samples + o.warmup) / o.rate);
    while (!listener.done() && Clock::now() < limit) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    listener.report();
    r.reset();
    return 0;
}

struct Result
{
    std::string mode;
    int n = 0;
    double median = 0, p90 = 0, min = 0;
    int valid = 0;
    std::string error;
};

Result runWay(const Options& o, const std::string& mode, const std::string& self, const std::string& dir)
{
    Result res;
    res.mode = mode;
    const std::string log = fmt::format("{}/reader_{}.log", dir, mode);
    auto reader = spawn("reader " + mode,
                        {self, "--role", "reader", "--mode", mode, "--domain", std::to_string(o.domain),
                         "--samples", std::to_string(o.samples), "--warmup", std::to_string(o.warmup), "--rate",
                         fmt::format("{}", mode == "defaults" ? std::min(o.rate, 4.0) : o.rate)},
                        log, SIGTERM);
    auto client = makeClient(mode, o.domain);
    std::unique_ptr<smx::AnyWriter> w;
    try {
        w = makeWriter(*client, mode);
    } catch (const std::exception&) {
        res.error = "cannot create the writer";
        return res;
    }
    // Until the reader says it matched.
    const auto t0 = Clock::now();
    auto readerSays = [&](const std::string& what) {
        std::ifstream in(log);
        std::stringstream s;
        s << in.rdbuf();
        return s.str().find(what) != std::string::npos;
    };
    while (!readerSays("matched") || w->matched() < 1) {
        if (!reader->alive() || Clock::now() - t0 > std::chrono::seconds(20)) {
            res.error = "the reader did not match in 20 s: " + reader->logTail();
            return res;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    auto cloud = std::make_unique<smx::msg::LabeledPointCloud>();
    cloud->width(kWidth);
    cloud->height(kHeight);
    cloud->xyz().resize(3 * kPoints);
    cloud->rgb().resize(3 * kPoints);
    cloud->labels().resize(kPoints);
    fillCloud(cloud->xyz().data(), cloud->rgb().data(), cloud->labels().data());
    // Fast DDS's default writer keeps 1 sample and its default transport needs tens of ms for one
    // cloud: at 20 Hz each cloud would replace the previous one before it got through, so that way
    // is paced at 4 Hz (a delivery, not a queue, is measured).
    const double rate = mode == "defaults" ? std::min(o.rate, 4.0) : o.rate;
    const auto period = std::chrono::duration<double>(1.0 / rate);
    auto next = Clock::now();
    for (int i = 0; i < o.samples + o.warmup; ++i) {
        next += std::chrono::duration_cast<Clock::duration>(period);
        std::this_thread::sleep_until(next);
        if (mode == "zero-copy") {
            void* p = w->loan();
            if (!p) {
                res.error = "loan_sample failed";
                return res;
            }
            auto* s = static_cast<smx::msg::PlainLabeledCloudVga*>(p);
            s->width(kWidth);
            s->height(kHeight);
            std::memcpy(s->xyz().data(), cloud->xyz().data(), 3 * kPoints * sizeof(float));
            std::memcpy(s->rgb().data(), cloud->rgb().data(), 3 * kPoints);
            std::memcpy(s->labels().data(), cloud->labels().data(), kPoints * sizeof(uint32_t));
            s->header().seq(i + 1);
            s->header().stamp_ns(monotonicNs());
            w->write(p);
        } else {
            cloud->header().seq(i + 1);
            cloud->header().stamp_ns(monotonicNs());
            w->write(cloud.get());
        }
    }
    // The reader exits once it has every sample (or 15 s after the last was due).
    const auto waitEnd = Clock::now() + std::chrono::seconds(30);
    while (reader->alive() && Clock::now() < waitEnd) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::ifstream in(log);
    static const std::regex re(R"(result (\S+) n=(\d+) median=([0-9.]+) p90=([0-9.]+) min=([0-9.]+) valid=(\d+))");
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_search(line, m, re)) {
            res.n = std::stoi(m[2]);
            res.median = std::stod(m[3]);
            res.p90 = std::stod(m[4]);
            res.min = std::stod(m[5]);
            res.valid = std::stoi(m[6]);
        }
    }
    if (res.n == 0) res.error = "no sample arrived: " + reader->logTail();
    w.reset();
    return res;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_zero_copy: one-way delivery of a VGA labeled cloud, zero-copy vs serialized vs defaults"};
    Options o;
    app.add_option("--samples", o.samples, "measured samples per way")->capture_default_str();
    app.add_option("--warmup", o.warmup, "samples sent first, not measured")->capture_default_str();
    app.add_option("--rate", o.rate, "samples per second")->capture_default_str();
    app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
    app.add_option("--role", o.role, "writer (the benchmark) or reader (its child)")->check(CLI::IsMember({"writer", "reader"}));
    app.add_option("--mode", o.mode, "the way (reader role)")->check(CLI::IsMember(kModes));
    CLI11_PARSE(app, argc, argv);
    if (o.role == "reader") return runReader(o);

    const std::string self = std::filesystem::canonical("/proc/self/exe").string();
    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_zero_copy_{}", getpid());
    std::filesystem::create_directories(dir);
    std::cout << fmt::format("smx_bench_zero_copy: 640x480 labeled cloud (5.84 MB), {} samples per way after {} "
                             "warm-up, {:g} Hz, domain {}; logs in {}\n",
                             o.samples, o.warmup, o.rate, o.domain, dir);
    std::vector<Result> results;
    for (const std::string& mode : kModes) {
        std::cout << "running: " << mode << " ...\n" << std::flush;
        try {
            results.push_back(runWay(o, mode, self, dir));
        } catch (const std::exception& e) {
            Result r;
            r.mode = mode;
            r.error = e.what();
            results.push_back(r);
        }
    }
    std::cout << fmt::format("\n  {:<12} {:>6} {:>12} {:>10} {:>10} {:>7}\n", "way", "n", "median ms", "p90 ms",
                             "min ms", "valid");
    for (const Result& r : results) {
        if (!r.error.empty()) {
            std::cout << fmt::format("  {:<12} error: {}\n", r.mode, r.error);
            continue;
        }
        std::cout << fmt::format("  {:<12} {:>6} {:>12.3f} {:>10.3f} {:>10.3f} {:>7}\n", r.mode, r.n, r.median, r.p90,
                                 r.min, r.valid);
    }
    const Result& zc = results[0];
    const Result& ser = results[1];
    const Result& def = results[2];
    std::cout << "\nTargets (issue 10; raw Fast DDS here, through smx ports next)\n";
    if (zc.error.empty()) {
        std::cout << fmt::format("zero-copy median delivery {:.3f} ms (target: at most 2 ms) {}\n", zc.median,
                                 zc.median <= 2 ? "PASS" : "MISS");
        if (ser.error.empty())
            std::cout << fmt::format("serialized / zero-copy {:.1f}x (target: at least 4x) {}\n", ser.median / zc.median,
                                     ser.median / zc.median >= 4 ? "PASS" : "MISS");
        if (def.error.empty())
            std::cout << fmt::format("defaults / zero-copy {:.1f}x (target: at least 30x) {}\n", def.median / zc.median,
                                     def.median / zc.median >= 30 ? "PASS" : "MISS");
    }
    std::filesystem::remove_all(dir);
    return 0;
}
