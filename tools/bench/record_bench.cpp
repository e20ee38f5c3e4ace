// smx_bench_record: `smx record` of VGA point clouds. A TabletopSimulator in its own `smx host`
// publishes its 640x480 cloud (4.6 MB of CDR) at a rate; `smx record` records it for a while;
// the file is then read back (smx_mcap) and the header sequence numbers say what was lost. First
// the target run (10 Hz for 60 s), then rising rates for shorter runs until one loses messages.
// Reports; does not assert.
#include "bench_process.h"

#include <smx/mcap.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <map>

using namespace smx::bench;

namespace {

struct Options
{
    double seconds = 60;      // the target run
    double rate = 10;         // Hz, the target run
    double stepSeconds = 10;  // each run of the rising rates
    std::vector<double> rates{15, 20, 30, 40, 60};
    int domain = 180;
    bool keep = false;
};

struct Result
{
    double rate = 0, seconds = 0;
    uint64_t recorded = 0, lost = 0, duplicated = 0;
    double megabytes = 0, recordedHz = 0;
    std::string note;
};

Result runOnce(const Options& o, double rate, double seconds, const std::string& dir)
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
    const std::string file = fmt::format("{}/record_{}.mcap", dir, rate);
    auto host = spawn("simulator",
                      {SMX_BENCH_SMX_BINARY, "host", "--scenario", scenario, "--process", "simulator", "--domain",
                       std::to_string(o.domain)},
                      dir + "/simulator.log", SIGTERM);
    std::this_thread::sleep_for(std::chrono::seconds(2));
    auto rec = spawn("record",
                     {SMX_BENCH_SMX_BINARY, "record", "/bench/points", "-o", file, "--duration",
                      fmt::format("{}", seconds + 2), "--domain", std::to_string(o.domain)},
                     dir + "/record.log", SIGTERM);
    const auto t0 = Clock::now();
    while (rec->alive() && Clock::now() - t0 < std::chrono::duration<double>(seconds + 30))
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    Result r;
    r.rate = rate;
    r.seconds = seconds;
    if (rec->alive() || !WIFEXITED(rec->status()) || WEXITSTATUS(rec->status()) != 0)
        throw std::runtime_error(fmt::format("smx record {}:\n{}", rec->describeExit(), rec->logTail()));
    host->stop(SIGTERM, std::chrono::seconds(3));
    // Sequence numbers from the first recorded one on: gaps are lost messages.
    uint64_t prev = 0, bytes = 0, firstLog = 0, lastLog = 0;
    smx::mcap::read(file, [&](const smx::mcap::Channel&, const smx::mcap::Message& m) {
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
    CLI11_PARSE(app, argc, argv);
    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_record_{}", getpid());
    std::filesystem::create_directories(dir);
    setenv("SMX_PLUGIN_PATH", SMX_BENCH_PLUGINS_DIR, 1);
    std::cout << fmt::format("smx_bench_record: TabletopSimulator 640x480 PointCloud -> smx record, {:.0f} s at {:.0f} Hz, "
                             "then {:.0f} s at each of the rising rates; domain {}; files in {}\n",
                             o.seconds, o.rate, o.stepSeconds, o.domain, dir);
    std::vector<Result> results;
    try {
        std::cout << fmt::format("running: {:.0f} Hz for {:.0f} s ...\n", o.rate, o.seconds) << std::flush;
        results.push_back(runOnce(o, o.rate, o.seconds, dir));
        if (o.stepSeconds > 0) {
            for (double rate : o.rates) {
                std::cout << fmt::format("running: {:.0f} Hz for {:.0f} s ...\n", rate, o.stepSeconds) << std::flush;
                results.push_back(runOnce(o, rate, o.stepSeconds, dir));
                if (results.back().lost > 0) break;
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_record: " << e.what() << "\nlogs in " << dir << "\n";
        return 1;
    }
    std::cout << fmt::format("\n  {:>8} {:>8} {:>10} {:>12} {:>6} {:>6} {:>10}\n", "rate", "seconds", "recorded",
                             "recorded/s", "lost", "twice", "MB");
    double best = 0;
    for (const Result& r : results) {
        std::cout << fmt::format("  {:>6.0f} Hz {:>6.0f} s {:>10} {:>10.1f}/s {:>6} {:>6} {:>10.0f}\n", r.rate, r.seconds,
                                 r.recorded, r.recordedHz, r.lost, r.duplicated, r.megabytes);
        if (r.lost == 0 && r.duplicated == 0) best = std::max(best, r.rate);
    }
    const Result& target = results.front();
    std::cout << fmt::format("  highest rate recorded without loss: {:.0f} Hz ({:.0f} MB/s of CDR)\n", best,
                             best * (target.recorded ? target.megabytes / double(target.recorded) : 0));
    std::cout << "\nTargets\n";
    std::cout << fmt::format("recording VGA clouds at {:.0f} Hz for {:.0f} s: {} lost, {} twice (target: none lost) {}\n",
                             target.rate, target.seconds, target.lost, target.duplicated,
                             target.lost == 0 && target.duplicated == 0 ? "PASS" : "MISS");
    if (!o.keep) std::filesystem::remove_all(dir);
    return 0;
}
