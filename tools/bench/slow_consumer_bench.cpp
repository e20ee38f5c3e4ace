// smx_bench_slow_consumer: a consumer that needs a second per cloud behind a 30 Hz stream of VGA
// clouds (a TabletopSimulator in its own `smx host`). Its input queue is bounded (the reader
// profile's depth and InputPort::kQueueBytes), so the clouds it cannot take are dropped and counted;
// its resident memory must not grow. Two slow runs: with the profile an input gets by default (no
// `qos:`: smx_reader, 32 samples, of which the 24 MiB byte bound keeps 5 VGA clouds) and with the
// sensor profile a scenario can give an input (qos: {in: smx_reader_sensor}, 4 samples). The
// consumer's RSS is read from /proc every second, beside a baseline run of the same consumer keeping
// up (work_s 0, default profile). Reports; does not assert.
#include "bench_process.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <regex>

using namespace smx::bench;

namespace {

struct Options
{
    double seconds = 120;
    double baselineSeconds = 30;
    double rate = 30;
    double workS = 1.0;
    int domain = 181;
};

double rssMb(pid_t pid)
{
    std::ifstream in(fmt::format("/proc/{}/status", pid));
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
    }
    return -1;
}

struct Run
{
    std::string profile;
    double workS = 0, seconds = 0;
    double rssFirst = -1;          // at the first cloud received
    double rssAt10 = -1, rssEnd = -1, rssMax = 0;
    std::vector<std::pair<double, double>> samples;  // (s since first cloud, MB)
    uint64_t received = 0, skipped = 0;
};

// The consumer's latest "received N (..., seq S), skipped K" line.
bool lastReceived(const std::string& log, uint64_t& received, uint64_t& skipped)
{
    std::ifstream in(log);
    static const std::regex re(R"(received (\d+) \(.*\), skipped (\d+))");
    bool found = false;
    for (std::string line; std::getline(in, line);) {
        std::smatch m;
        if (std::regex_search(line, m, re)) {
            received = std::stoull(m[1]);
            skipped = std::stoull(m[2]);
            found = true;
        }
    }
    return found;
}

Run runOnce(const Options& o, double workS, double seconds, const std::string& profile, const std::string& dir)
{
    const std::string scenario = fmt::format("{}/slow_consumer_{}_{}.yaml", dir, workS, profile);
    {
        std::ofstream f(scenario);
        f << fmt::format(R"(scenario: slow_consumer_bench
components:
  - name: simulator
    type: TabletopSimulator
    properties: {{scene: random, seed: 1, rate_hz: {}}}
    outputs: {{cloud: /bench/points, ground_truth: /bench/truth, hand: /bench/hand, push_result: /bench/push_result}}
  - name: consumer
    type: SlowCloudSink
    properties: {{work_s: {}}}
    inputs: {{in: /bench/points}}
{}
)",
                         o.rate, workS, profile.empty() ? "" : fmt::format("    qos: {{in: {}}}", profile));
    }
    const std::string consumerLog = fmt::format("{}/consumer_{}_{}.log", dir, workS, profile);
    auto consumer = spawn("consumer",
                          {SMX_BENCH_SMX_BINARY, "host", "--scenario", scenario, "--process", "consumer", "--domain",
                           std::to_string(o.domain)},
                          consumerLog, SIGTERM);
    auto simulator = spawn("simulator",
                           {SMX_BENCH_SMX_BINARY, "host", "--scenario", scenario, "--process", "simulator", "--domain",
                            std::to_string(o.domain)},
                           fmt::format("{}/simulator_{}_{}.log", dir, workS, profile), SIGTERM);
    Run r;
    r.profile = profile.empty() ? "default" : profile;
    r.workS = workS;
    r.seconds = seconds;
    // From the first cloud on.
    const auto wait0 = Clock::now();
    uint64_t received = 0, skipped = 0;
    while (!lastReceived(consumerLog, received, skipped)) {
        if (!consumer->alive() || !simulator->alive() || Clock::now() - wait0 > std::chrono::seconds(30))
            throw std::runtime_error("no cloud reached the consumer in 30 s:\n" + consumer->logTail() + simulator->logTail());
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    const auto t0 = Clock::now();
    r.rssFirst = rssMb(consumer->pid());
    for (int i = 1; Clock::now() - t0 < std::chrono::duration<double>(seconds); ++i) {
        std::this_thread::sleep_until(t0 + std::chrono::seconds(i));
        if (!consumer->alive()) throw std::runtime_error("the consumer died: " + consumer->describeExit() + "\n" + consumer->logTail());
        const double mb = rssMb(consumer->pid());
        r.samples.emplace_back(smx::bench::seconds(Clock::now() - t0), mb);
        r.rssMax = std::max(r.rssMax, mb);
        if (i == 10) r.rssAt10 = mb;
        r.rssEnd = mb;
    }
    lastReceived(consumerLog, r.received, r.skipped);
    simulator->stop(SIGTERM, std::chrono::seconds(3));
    consumer->stop(SIGTERM, std::chrono::seconds(5));
    return r;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_slow_consumer: resident memory of a 1 Hz consumer behind a 30 Hz VGA cloud stream"};
    Options o;
    app.add_option("--seconds", o.seconds, "the slow consumer's run, from its first cloud")->capture_default_str();
    app.add_option("--baseline-seconds", o.baselineSeconds, "the baseline run (a consumer that keeps up; 0: none)")
        ->capture_default_str();
    app.add_option("--rate", o.rate, "the stream's rate, Hz")->capture_default_str();
    app.add_option("--work", o.workS, "seconds the slow consumer spends on each cloud")->capture_default_str();
    app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_slow_consumer_{}", getpid());
    std::filesystem::create_directories(dir);
    setenv("SMX_PLUGIN_PATH", SMX_BENCH_EXAMPLES_DIR, 1);
    std::cout << fmt::format("smx_bench_slow_consumer: TabletopSimulator 640x480 PointCloud at {:.0f} Hz -> "
                             "SlowCloudSink ({:g} s a cloud) for {:.0f} s; baseline: the same consumer keeping up "
                             "(0 s a cloud) for {:.0f} s; domain {}; logs in {}\n",
                             o.rate, o.workS, o.seconds, o.baselineSeconds, o.domain, dir);
    Run base;
    std::vector<Run> slow;
    try {
        if (o.baselineSeconds > 0) {
            std::cout << "running: baseline (default profile) ...\n" << std::flush;
            base = runOnce(o, 0.0, o.baselineSeconds, "", dir);
        }
        for (const std::string profile : {"", "smx_reader_sensor"}) {
            std::cout << "running: slow consumer (" << (profile.empty() ? "default profile" : profile) << ") ...\n"
                      << std::flush;
            slow.push_back(runOnce(o, o.workS, o.seconds, profile, dir));
        }
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_slow_consumer: " << e.what() << "\nlogs in " << dir << "\n";
        return 1;
    }
    std::cout << "\n  consumer RSS (MB) over time, from its first cloud\n";
    std::cout << fmt::format("  {:>8} {:>14} {:>18} {:>12}\n", "s", "slow default", "slow sensor (4)", "baseline");
    for (size_t i = 0; i < slow[0].samples.size(); ++i) {
        const size_t s = i + 1;
        if (!(s <= 5 || s % 10 == 0 || i + 1 == slow[0].samples.size())) continue;
        std::string b = i < base.samples.size() ? fmt::format("{:.1f}", base.samples[i].second) : "-";
        std::string q = i < slow[1].samples.size() ? fmt::format("{:.1f}", slow[1].samples[i].second) : "-";
        std::cout << fmt::format("  {:>8} {:>14.1f} {:>18} {:>12}\n", s, slow[0].samples[i].second, q, b);
    }
    auto row = [](const std::string& what, const Run& r) {
        return fmt::format("  {:<26} {:>7.0f} s {:>10.1f} {:>10.1f} {:>10.1f} {:>10.1f} {:>9} {:>9}\n", what, r.seconds,
                           r.rssFirst, r.rssAt10, r.rssMax, r.rssEnd, r.received, r.skipped);
    };
    std::cout << fmt::format("\n  {:<26} {:>9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9}\n", "run (reader profile)",
                             "length", "RSS first", "RSS 10 s", "RSS max", "RSS end", "received", "skipped");
    for (const Run& r : slow) std::cout << row("slow, " + r.profile, r);
    if (o.baselineSeconds > 0) std::cout << row("baseline, " + base.profile, base);
    std::cout << "\n";
    for (const Run& r : slow) {
        std::cout << fmt::format("  slow ({}): max − first {:+.1f} MB, end − 10 s {:+.1f} MB; skipped {} of {} clouds "
                                 "(dropped by its bounded history)",
                                 r.profile, r.rssMax - r.rssFirst, r.rssEnd - r.rssAt10, r.skipped, r.skipped + r.received);
        if (o.baselineSeconds > 0 && base.rssEnd > 0)
            std::cout << fmt::format("; RSS at the end {:.2f} × the baseline's", r.rssEnd / base.rssEnd);
        std::cout << "\n";
    }
    std::cout << "\nTargets\n";
    for (const Run& r : slow) {
        const double growth = r.rssMax - r.rssFirst;
        std::cout << fmt::format("slow consumer ({:g} s a cloud, {}) behind {:.0f} Hz VGA for {:.0f} s: RSS max − first "
                                 "{:+.1f} MB (target: within 50 MB) {}\n",
                                 o.workS, r.profile, o.rate, o.seconds, growth, std::abs(growth) <= 50 ? "PASS" : "MISS");
    }
    std::filesystem::remove_all(dir);
    return 0;
}
