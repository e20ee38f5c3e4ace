// smx_bench_monitor: what monitoring costs a host. Three `smx host` processes run Ticker (100 Hz,
// 1 kB) -> Relay -> Sink; each host's CPU is measured over a window with monitoring on (ComponentStatus
// at 1 Hz and on every change, LogRecords; a StatusWatcher in this process receives them, as
// `smx monitor` would) and with SMX_MONITORING=off (the baseline, same run otherwise). The modes
// alternate, rounds times. Reports; does not assert.
#include "bench_process.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/process_stats.h>
#include <smx/status_watcher.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <map>

using namespace smx::bench;

namespace {

struct Options
{
    int rounds = 3;
    double seconds = 10;
    double settle = 3;
    int domain = 170;
    double rate = 100;
    int payload = 1000;
};

const char* kProcesses[] = {"ticker", "relay", "sink"};

std::string scenarioText(const Options& o)
{
    return fmt::format(R"(scenario: monitor_bench
components:
  - name: ticker
    type: Ticker
    properties: {{rate_hz: {}, payload_bytes: {}}}
    outputs: {{out: /bench/ticks}}
  - name: relay
    type: Relay
    inputs: {{in: /bench/ticks}}
    outputs: {{out: /bench/relayed}}
  - name: sink
    type: Sink
    inputs: {{in: /bench/relayed}}
)",
                       o.rate, o.payload);
}

struct Round
{
    std::map<std::string, double> cpu; // per process, %
    size_t statuses = 0;               // received by this process during the window (monitoring on)
    size_t relayed = 0;                // /bench/relayed messages received here in the window: the flow runs
};

Round runRound(const Options& o, const std::string& file, bool monitoring, const std::string& logDir)
{
    if (monitoring)
        unsetenv("SMX_MONITORING");
    else
        setenv("SMX_MONITORING", "off", 1);
    smx::Client participant(o.domain);
    smx::StatusWatcher watcher(participant);
    std::atomic<size_t> statuses{0};
    watcher.onStatus([&](const smx::msg::ComponentStatus&) { ++statuses; });
    std::atomic<size_t> relayed{0};
    smx::AnyReader flow(participant, "/bench/relayed", smx::msg::typeOf<smx::msg::Payload>(),
                             [&](const void*) { ++relayed; });
    std::vector<std::unique_ptr<Child>> hosts;
    for (const char* p : kProcesses) {
        hosts.push_back(spawn(p,
                              {SMX_BENCH_SMX_BINARY, "host", "--scenario", file, "--process", p, "--domain",
                               std::to_string(o.domain)},
                              fmt::format("{}/{}_{}.log", logDir, p, monitoring ? "on" : "off"), SIGTERM));
    }
    unsetenv("SMX_MONITORING");
    std::this_thread::sleep_for(std::chrono::milliseconds(int(o.settle * 1000)));
    std::vector<smx::ProcessSample> before;
    for (auto& h : hosts) before.push_back(smx::sampleProcess(h->pid()));
    const size_t statusesBefore = statuses, relayedBefore = relayed;
    std::this_thread::sleep_for(std::chrono::milliseconds(int(o.seconds * 1000)));
    Round r;
    for (size_t k = 0; k < hosts.size(); ++k) {
        if (!hosts[k]->alive())
            throw std::runtime_error(fmt::format("host {} died: {}\n{}", hosts[k]->name(), hosts[k]->describeExit(),
                                                 hosts[k]->logTail()));
        r.cpu[hosts[k]->name()] = smx::cpuPercent(before[k], smx::sampleProcess(hosts[k]->pid()));
    }
    r.statuses = statuses - statusesBefore;
    r.relayed = relayed - relayedBefore;
    for (auto& h : hosts) h->stop(SIGTERM, std::chrono::seconds(3));
    return r;
}

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0 : s / double(v.size());
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_monitor: CPU a host spends on monitoring (status and log publishing)"};
    Options o;
    app.add_option("--rounds", o.rounds, "rounds, each with monitoring off and on")->capture_default_str();
    app.add_option("--seconds", o.seconds, "measured window per mode")->capture_default_str();
    app.add_option("--settle", o.settle, "seconds after start before measuring")->capture_default_str();
    app.add_option("--domain", o.domain, "DDS domain")->capture_default_str();
    app.add_option("--rate", o.rate, "ticker rate, Hz")->capture_default_str();
    app.add_option("--payload", o.payload, "ticker payload, bytes")->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_monitor_{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/monitor_bench.yaml";
    {
        std::ofstream f(file);
        f << scenarioText(o);
    }
    setenv("SMX_PLUGIN_PATH", SMX_BENCH_EXAMPLES_DIR, 1);
    std::cout << fmt::format("smx_bench_monitor: Ticker {} Hz ({} B) -> Relay -> Sink, one `smx host` each, domain {}; "
                             "{} rounds of {:.0f} s with monitoring off, then on ({:.0f} s settling each)\n",
                             o.rate, o.payload, o.domain, o.rounds, o.seconds, o.settle);
    std::map<std::string, std::vector<double>> on, off;
    std::vector<double> statusRates, flowOff, flowOn;
    try {
        for (int round = 1; round <= o.rounds; ++round) {
            std::cout << fmt::format("running: round {} ...\n", round) << std::flush;
            const Round a = runRound(o, file, false, dir);
            const Round b = runRound(o, file, true, dir);
            for (const auto& [p, c] : a.cpu) off[p].push_back(c);
            for (const auto& [p, c] : b.cpu) on[p].push_back(c);
            statusRates.push_back(double(b.statuses) / o.seconds);
            flowOff.push_back(double(a.relayed) / o.seconds);
            flowOn.push_back(double(b.relayed) / o.seconds);
        }
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_monitor: " << e.what() << "\nlogs in " << dir << "\n";
        return 1;
    }
    std::cout << "\nCPU per host (% of one core, mean over the rounds; per round in brackets)\n";
    std::cout << fmt::format("  {:<8} {:>14} {:>14} {:>12}\n", "host", "monitoring off", "monitoring on", "cost");
    double worst = -1e9;
    for (const char* p : kProcesses) {
        std::string offs, ons;
        for (double c : off[p]) offs += fmt::format(" {:.2f}", c);
        for (double c : on[p]) ons += fmt::format(" {:.2f}", c);
        const double cost = mean(on[p]) - mean(off[p]);
        worst = std::max(worst, cost);
        std::cout << fmt::format("  {:<8} {:>12.2f} % {:>12.2f} % {:>+10.2f} %   [off{}] [on{}]\n", p, mean(off[p]),
                                 mean(on[p]), cost, offs, ons);
    }
    std::cout << fmt::format("  statuses received by this process: {:.1f} per second (3 components at 1 Hz plus changes)\n",
                             mean(statusRates));
    std::cout << fmt::format("  /bench/relayed received by this process: {:.1f} msgs/s with monitoring off, {:.1f} with it on\n",
                             mean(flowOff), mean(flowOn));
    std::cout << "\nTargets\n";
    std::cout << fmt::format("monitoring cost per host, worst: {:+.2f} % CPU (target < 1 %) {}\n", worst,
                             worst < 1.0 ? "PASS" : "MISS");
    std::filesystem::remove_all(dir);
    return 0;
}
