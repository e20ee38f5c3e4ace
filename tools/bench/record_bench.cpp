// smx_bench_record: `smx record` of VGA point clouds. A TabletopSimulator in its own `smx host`
// publishes its 640x480 cloud (4.6 MB of CDR) at a rate; `smx record` records it for a while;
// the file is then read back (smx_mcap) and the header sequence numbers say what was lost. First
// the target run (10 Hz for 60 s) twice: without the Foxglove views (--no-foxglove) and with them
// (smx record's default: a foxglove::PointCloud beside each cloud); then rising rates, with the views,
// for shorter runs until one loses messages. Reports messages, lost, bytes/s and the recorder's CPU;
// does not assert.
#include "bench_process.h"

#include <smx/mcap.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace smx::bench;

namespace {

struct Options
{
    double seconds = 60;      // the target run
    double rate = 10;         // Hz, the target run
    double stepSeconds = 10;  // each run of the rising rates
    std::vector<double> rates{15, 20, 30, 40, 60};
    bool compare = true;      // the target run without the Foxglove views too
    int domain = 180;
    bool keep = false;
};

struct Result
{
    double rate = 0, seconds = 0;
    bool foxglove = true;
    uint64_t recorded = 0, lost = 0, duplicated = 0, views = 0;
    double megabytes = 0, recordedHz = 0, fileMegabytes = 0, bytesPerSecond = 0;
    double cpuSeconds = 0, wallSeconds = 0; // of the smx record process
    std::string note;
};

// utime + stime of a live process, s (/proc/<pid>/stat fields 14 and 15).
double cpuSecondsOf(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    if (!std::getline(in, line)) return -1;
    std::istringstream rest(line.substr(line.rfind(')') + 2));
    std::string field;
    unsigned long long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) utime = std::stoull(field);
        if (i == 15) stime = std::stoull(field);
    }
    return double(utime + stime) / double(sysconf(_SC_CLK_TCK));
}

Result runOnce(const Options& o, double rate, double seconds, const std::string& dir, bool foxglove)
{
    const std::string scenario = fmt::format("{}/record_bench_{}.yaml", dir, rate);
    {
        std::ofstream f(scenario);
        f << fmt::format(R"(scenario: record_bench
components:
  - name: simulator
    type: TabletopSimulator
    properties: {{scene: random, seed: 1, rate_hz: {}}}
    outputs: {{cloud: /bench/points, ground_truth: /bench/truth, hand: /bench/hand, push_result: /bench/push_result}}
)",
                         rate);
    }
    const std::string file = fmt::format("{}/record_{}{}.mcap", dir, rate, foxglove ? "_foxglove" : "");
    auto host = spawn("simulator",
                      {SMX_BENCH_SMX_BINARY, "host", "--scenario", scenario, "--process", "simulator", "--domain",
                       std::to_string(o.domain)},
                      dir + "/simulator.log", SIGTERM);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    std::vector<std::string> args{SMX_BENCH_SMX_BINARY, "record", "/bench/points", "-o", file, "--duration",
                                  fmt::format("{}", seconds + 2), "--domain", std::to_string(o.domain)};
    if (!foxglove) args.push_back("--no-foxglove");
    auto rec = spawn("record", args, dir + "/record.log", SIGTERM);
    const auto t0 = Clock::now();
    Result r;
    // The recorder's CPU time, read while it lives (its last 100 ms are not counted).
    while (rec->alive() && Clock::now() - t0 < std::chrono::duration<double>(seconds + 30)) {
        const double cpu = cpuSecondsOf(rec->pid());
        if (cpu >= 0) r.cpuSeconds = cpu, r.wallSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    r.foxglove = foxglove;
    r.rate = rate;
    r.seconds = seconds;
    if (rec->alive() || !WIFEXITED(rec->status()) || WEXITSTATUS(rec->status()) != 0)
        throw std::runtime_error(fmt::format("smx record {}:\n{}", rec->describeExit(), rec->logTail()));
    host->stop(SIGTERM, std::chrono::seconds(3));
    // Sequence numbers from the first recorded one on: gaps are lost messages.
    uint64_t prev = 0, bytes = 0, allBytes = 0, firstLog = 0, lastLog = 0;
    smx::mcap::read(file, [&](const smx::mcap::Channel& c, const smx::mcap::Message& m) {
        allBytes += m.data.size();
        if (c.topic != "/bench/points") {
            if (c.topic == "/bench/points/foxglove") ++r.views;
            return;
        }
        if (r.recorded == 0)
            firstLog = m.logTime;
        else if (m.sequence <= prev)
            ++r.duplicated;
        else
            r.lost += m.sequence - prev - 1;
        prev = std::max<uint64_t>(prev, m.sequence);
        lastLog = m.logTime;
        ++r.recorded;
        bytes += m.data.size();
    });
    r.megabytes = double(bytes) / 1e6;
    r.recordedHz = lastLog > firstLog ? double(r.recorded - 1) / (double(lastLog - firstLog) * 1e-9) : 0;
    r.bytesPerSecond = lastLog > firstLog ? double(allBytes) / (double(lastLog - firstLog) * 1e-9) : 0;
    r.fileMegabytes = double(std::filesystem::file_size(file)) / 1e6;
    if (!o.keep) std::filesystem::remove(file);
    return r;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_record: smx record of VGA point clouds, messages lost by header sequence numbers"};
    Options o;
    app.add_option("--seconds", o.seconds, "the target run's length")->capture_default_str();
    app.add_option("--rate", o.rate, "the target run's rate, Hz")->capture_default_str();
    app.add_option("--step-seconds", o.stepSeconds, "length of each rising-rate run (0: none)")->capture_default_str();
    app.add_option("--rates", o.rates, "the rising rates, Hz");
    app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
    app.add_flag("--keep", o.keep, "keep the recordings");
    app.add_flag("!--no-compare", o.compare, "the target run with the Foxglove views only");
    CLI11_PARSE(app, argc, argv);
    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_record_{}", getpid());
    std::filesystem::create_directories(dir);
    setenv("SMX_PLUGIN_PATH", SMX_BENCH_PLUGINS_DIR, 1);
    std::cout << fmt::format("smx_bench_record: TabletopSimulator 640x480 PointCloud -> smx record, {:.0f} s at {:.0f} Hz, "
                             "then {:.0f} s at each of the rising rates; domain {}; files in {}\n",
                             o.seconds, o.rate, o.stepSeconds, o.domain, dir);
    std::vector<Result> results;
    try {
        if (o.compare) {
            std::cout << fmt::format("running: {:.0f} Hz for {:.0f} s, no Foxglove views ...\n", o.rate, o.seconds)
                      << std::flush;
            results.push_back(runOnce(o, o.rate, o.seconds, dir, false));
        }
        std::cout << fmt::format("running: {:.0f} Hz for {:.0f} s, with Foxglove views ...\n", o.rate, o.seconds)
                  << std::flush;
        results.push_back(runOnce(o, o.rate, o.seconds, dir, true));
        if (o.stepSeconds > 0) {
            for (double rate : o.rates) {
                std::cout << fmt::format("running: {:.0f} Hz for {:.0f} s, with Foxglove views ...\n", rate, o.stepSeconds)
                          << std::flush;
                results.push_back(runOnce(o, rate, o.stepSeconds, dir, true));
                if (results.back().lost > 0) break;
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_record: " << e.what() << "\nlogs in " << dir << "\n";
        return 1;
    }
    std::cout << fmt::format("\n  {:>8} {:>8} {:>8} {:>10} {:>12} {:>6} {:>6} {:>8} {:>10} {:>9} {:>12}\n", "views", "rate",
                             "seconds", "recorded", "recorded/s", "lost", "twice", "views", "MB/s", "file MB",
                             "record CPU");
    double best = 0;
    for (const Result& r : results) {
        std::cout << fmt::format("  {:>8} {:>6.0f} Hz {:>6.0f} s {:>10} {:>10.1f}/s {:>6} {:>6} {:>8} {:>10.1f} {:>9.0f} "
                                 "{:>6.1f} s {:>3.0f}%\n",
                                 r.foxglove ? "foxglove" : "none", r.rate, r.seconds, r.recorded, r.recordedHz, r.lost,
                                 r.duplicated, r.views, r.bytesPerSecond / 1e6, r.fileMegabytes, r.cpuSeconds,
                                 r.wallSeconds > 0 ? 100 * r.cpuSeconds / r.wallSeconds : 0);
        if (r.foxglove && r.lost == 0 && r.duplicated == 0) best = std::max(best, r.rate);
    }
    const Result& target = results[o.compare ? 1 : 0];
    std::cout << fmt::format("  highest rate recorded without loss, with the views: {:.0f} Hz ({:.0f} MB/s of smx CDR)\n", best,
                             best * (target.recorded ? target.megabytes / double(target.recorded) : 0));
    std::cout << "\nTargets\n";
    if (o.compare) {
        const Result& plain = results.front();
        std::cout << fmt::format("recording VGA clouds at {:.0f} Hz for {:.0f} s without Foxglove views: {} lost, {} twice "
                                 "(target: none lost) {}\n",
                                 plain.rate, plain.seconds, plain.lost, plain.duplicated,
                                 plain.lost == 0 && plain.duplicated == 0 ? "PASS" : "MISS");
    }
    std::cout << fmt::format("recording VGA clouds at {:.0f} Hz for {:.0f} s with Foxglove views: {} lost, {} twice, {} "
                             "views of {} clouds (target: none lost, a view of every cloud) {}\n",
                             target.rate, target.seconds, target.lost, target.duplicated, target.views, target.recorded,
                             target.lost == 0 && target.duplicated == 0 && target.views == target.recorded ? "PASS"
                                                                                                           : "MISS");
    if (!o.keep) std::filesystem::remove_all(dir);
    return 0;
}
