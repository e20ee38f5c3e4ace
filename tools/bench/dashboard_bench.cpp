// smx_bench_dashboard: what `smx dashboard` costs with many pages open (issue 11). The main
// scenario runs under `smx run`; `smx dashboard` follows it; this process opens N event streams
// from loopback (each what one open page receives: a status document at 2 Hz, the log records) and
// measures the dashboard's CPU over a window, against the same window with no viewer (the
// baseline, same run). Reports; does not assert.
#include "bench_process.h"

#include <smx/process_stats.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <thread>

using namespace smx::bench;

namespace {

struct Options
{
    int viewers = 50;
    double seconds = 10;
    double settle = 3;
    int domain = 175;
    double targetCpu = 10;  // % of one core
    double targetRate = 2;  // status updates per second on each page
};

struct Viewer
{
    std::atomic<long> statuses{0};
    std::atomic<long> bytes{0};
    std::atomic<bool> open{false};
};

// The port the dashboard printed ("http://127.0.0.1:<port>/"); 0 until then.
int portOf(const Child& dashboard)
{
    std::ifstream f(dashboard.log());
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::smatch m;
    return std::regex_search(text, m, std::regex(R"(http://[^:]+:(\d+)/)")) ? std::stoi(m[1]) : 0;
}

struct Window
{
    double cpu = 0;           // dashboard, % of one core
    double minRate = 0;       // status events per second, the slowest viewer
    double medianRate = 0;
    double mbPerS = 0;        // all viewers together
};

Window measure(pid_t dashboard, std::vector<std::unique_ptr<Viewer>>& viewers, double seconds)
{
    std::vector<long> s0, b0;
    for (auto& v : viewers) s0.push_back(v->statuses), b0.push_back(v->bytes);
    const smx::ProcessSample a = smx::sampleProcess(dashboard);
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
    const smx::ProcessSample b = smx::sampleProcess(dashboard);
    Window w;
    w.cpu = smx::cpuPercent(a, b);
    std::vector<double> rates;
    double bytes = 0;
    for (size_t i = 0; i < viewers.size(); ++i) {
        rates.push_back((viewers[i]->statuses - s0[i]) / seconds);
        bytes += double(viewers[i]->bytes - b0[i]);
    }
    if (!rates.empty()) {
        w.minRate = *std::min_element(rates.begin(), rates.end());
        w.medianRate = median(rates);
    }
    w.mbPerS = bytes / seconds / 1e6;
    return w;
}

int run(const Options& o)
{
    const std::string dir = std::filesystem::temp_directory_path() / fmt::format("smx_bench_dashboard_{}", getpid());
    std::filesystem::create_directories(dir);
    const std::string domain = std::to_string(o.domain);
    auto scenario = spawn("smx run",
                          {SMX_BENCH_SMX_BINARY, "run", SMX_BENCH_SOURCE_DIR "/scenarios/lccp_push_verification.yaml",
                           "--domain", domain, "--set", "evaluator.output_dir=" + dir + "/eval", "--keep-running"},
                          dir + "/run.log", SIGTERM);
    auto dashboard = spawn("smx dashboard",
                           {SMX_BENCH_SMX_BINARY, "dashboard", "--port", "0", "--bind", "127.0.0.1", "--domain", domain,
                            "--max-viewers", std::to_string(o.viewers + 8)},
                           dir + "/dashboard.log", SIGTERM);
    int port = 0;
    waitUntil([&] { return (port = portOf(*dashboard)) > 0; }, *dashboard, std::chrono::seconds(20), "the dashboard's port");
    httplib::Client client("127.0.0.1", port);
    size_t components = 0;
    waitUntil(
        [&] {
            auto r = client.Get("/api/status");
            if (!r || r->status != 200) return false;
            const auto j = nlohmann::json::parse(r->body);
            components = j["components"].size();
            if (components < 4) return false;
            for (const auto& c : j["components"])
                if (c["shown_state"] != "connected") return false;
            return true;
        },
        *scenario, std::chrono::seconds(60), "the main scenario's 4 components connected, seen by the dashboard");
    const size_t docBytes = client.Get("/api/status")->body.size();
    std::cout << fmt::format("smx_bench_dashboard: main scenario ({} components, status document {:.1f} kB), "
                             "dashboard pid {} on port {}; windows of {:.0f} s\n",
                             components, docBytes / 1e3, dashboard->pid(), port, o.seconds)
              << std::flush;

    std::this_thread::sleep_for(std::chrono::duration<double>(o.settle));
    std::vector<std::unique_ptr<Viewer>> none;
    const Window idle = measure(dashboard->pid(), none, o.seconds);

    // The pages: one event stream each, as EventSource keeps it open.
    std::atomic<bool> stop{false};
    std::vector<std::unique_ptr<Viewer>> viewers;
    std::vector<std::thread> threads;
    for (int i = 0; i < o.viewers; ++i) {
        viewers.push_back(std::make_unique<Viewer>());
        Viewer* v = viewers.back().get();
        threads.emplace_back([v, port, &stop] {
            httplib::Client c("127.0.0.1", port);
            c.set_read_timeout(5, 0);
            std::string pending;
            c.Get("/api/events", [&](const char* data, size_t n) {
                v->open = true;
                v->bytes += long(n);
                pending.append(data, n);
                size_t pos;
                while ((pos = pending.find("\n\n")) != std::string::npos) {
                    if (pending.rfind("event: status", 0) == 0) ++v->statuses;
                    pending.erase(0, pos + 2);
                }
                return !stop.load();
            });
        });
    }
    waitUntil(
        [&] {
            for (auto& v : viewers)
                if (!v->open) return false;
            return true;
        },
        *dashboard, std::chrono::seconds(20), "every viewer's event stream open");
    std::this_thread::sleep_for(std::chrono::duration<double>(o.settle));
    const Window loaded = measure(dashboard->pid(), viewers, o.seconds);
    stop = true;
    for (auto& t : threads) t.join();

    std::cout << fmt::format("  {:<26} {:>12} {:>16} {:>16} {:>10}\n", "", "CPU (1 core)", "status/s, min", "status/s, median",
                             "MB/s out");
    std::cout << fmt::format("  {:<26} {:>10.2f} % {:>16} {:>16} {:>10}\n", "no viewer (baseline)", idle.cpu, "-", "-", "-");
    std::cout << fmt::format("  {:<26} {:>10.2f} % {:>16.2f} {:>16.2f} {:>10.2f}\n",
                             fmt::format("{} viewers", o.viewers), loaded.cpu, loaded.minRate, loaded.medianRate,
                             loaded.mbPerS);
    std::cout << fmt::format("  {} viewers vs baseline: +{:.2f} % of a core ({:.2f} % per viewer)\n", o.viewers,
                             loaded.cpu - idle.cpu, (loaded.cpu - idle.cpu) / o.viewers);
    std::cout << "\nTargets\n";
    const bool ok = loaded.cpu < o.targetCpu && loaded.minRate >= o.targetRate * 0.95;
    std::cout << fmt::format("{} viewers, each page at >= {:.0f} Hz (slowest {:.2f} Hz), dashboard CPU {:.2f} % "
                             "(target < {:.0f} % of one core) {}\n",
                             o.viewers, o.targetRate, loaded.minRate, loaded.cpu, o.targetCpu, ok ? "PASS" : "MISS");
    std::filesystem::remove_all(dir);
    return 0;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_dashboard: smx dashboard's CPU with N pages open (event streams from loopback)"};
    Options o;
    app.add_option("--viewers", o.viewers, "event streams open at once")->default_val(50)->check(CLI::Range(1, 500));
    app.add_option("--seconds", o.seconds, "measuring window")->default_val(10.0)->check(CLI::Range(1.0, 600.0));
    app.add_option("--domain", o.domain, "DDS domain id")->default_val(175);
    CLI11_PARSE(app, argc, argv);
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_dashboard: " << e.what() << "\n";
        return 1;
    }
}
