// smx monitor: scenario -> process -> component, live, from nothing but the DDS domain
// (the ComponentStatus every host publishes on smx/monitor/status, TRANSIENT_LOCAL, at 1 Hz and
// on every change).
#include "common.h"
#include "status_json.h"

#include <smx/client.h>
#include <smx/host.h>
#include <smx/status_watcher.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <iostream>
#include <set>
#include <map>
#include <tuple>

namespace smx::cli {
namespace {

struct MonitorOptions
{
    std::optional<int> domain;
    bool once = false;
    bool json = false;
    double wait = 2.0;   // --once: seconds to collect statuses
    double period = 1.0; // seconds between refreshes
    double stale = 3.5;  // a status older than this: the host stopped publishing
};

// A component whose host stopped publishing (a link down, a machine gone) shows disconnected, with
// what it last said; one that exited says so itself.
std::string stateOf(const msg::ComponentStatus& s, const MonitorOptions& o)
{
    if (ageSeconds(s) <= o.stale || s.state() == "exited") return s.state();
    return fmt::format("disconnected (no status for {:.0f} s; last {})", ageSeconds(s), s.state());
}

std::string megabytes(uint64_t bytes)
{
    return fmt::format("{:.1f} MB", double(bytes) / 1e6);
}

std::string shortType(const std::string& t)
{
    const auto pos = t.rfind("::");
    return pos == std::string::npos ? t : t.substr(pos + 2);
}

// After a hot swap: the build that ran before, and how many swaps there were.
std::string swapped(const msg::ComponentStatus& s)
{
    if (s.swaps() == 0) return {};
    return fmt::format(" (swapped {}x, was {})", s.swaps(), s.previous_build_id());
}

// The tree for a terminal.
std::string tree(const StatusWatcher::Statuses& all, const MonitorOptions& o, int domain)
{
    std::string out;
    const std::time_t now = std::time(nullptr);
    char clock[16];
    std::strftime(clock, sizeof clock, "%H:%M:%S", std::localtime(&now));
    out += fmt::format("smx monitor: domain {}, {} component(s), {}{}\n", domain, all.size(), clock,
                       o.once ? "" : " (Ctrl-C to stop)");
    std::string scenario = "\x01", process = "\x01";
    for (const auto& [key, sp] : ordered(all)) {
        const msg::ComponentStatus& s = *sp;
        if (s.scenario() != scenario) {
            scenario = s.scenario();
            process = "\x01";
            out += fmt::format("scenario {}\n", scenario.empty() ? "(none)" : scenario);
        }
        if (s.process() != process) {
            process = s.process();
            out += fmt::format("  process {} on {} pid {}: cpu {:.1f} %, rss {}\n", process, s.hostname(), s.pid(),
                               s.cpu_percent(), megabytes(s.rss_bytes()));
        }
        out += fmt::format("    {:<14} {:<22} {:<12} build {}{}\n", s.component_name(), s.component_type(),
                           stateOf(s, o), s.build_id(), swapped(s));
        if (!s.last_error().empty()) out += fmt::format("      error: {}\n", s.last_error());
        for (const auto& p : s.ports()) {
            out += fmt::format("      {:<3} {:<14} {:<28} {:<18} {:>8} msgs {:>8.1f} Hz", p.is_input() ? "in" : "out",
                               p.name(), p.topic(), shortType(p.type_name()), p.count(), p.rate_hz());
            if (p.is_input()) out += fmt::format("  latency {:.2f} ms, {} dropped", p.latency_ms(), p.drops());
            out += p.zero_copy_matched() > 0 || p.zero_copy() > 0
                       ? fmt::format("  ({} matched; zero-copy: {} matched, {} msgs)\n", p.matched(),
                                     p.zero_copy_matched(), p.zero_copy())
                       : fmt::format("  ({} matched)\n", p.matched());
        }
    }
    if (all.empty()) out += "  (no component has published a status yet)\n";
    return out;
}

// One plain line per component, for pipes and logs.
std::string lines(const StatusWatcher::Statuses& all, const MonitorOptions& o)
{
    std::string out;
    const std::time_t now = std::time(nullptr);
    char clock[16];
    std::strftime(clock, sizeof clock, "%H:%M:%S", std::localtime(&now));
    for (const auto& [key, sp] : ordered(all)) {
        const msg::ComponentStatus& s = *sp;
        std::string ports;
        for (const auto& p : s.ports())
            ports += fmt::format(" {}:{}={:.1f}Hz/{}", p.is_input() ? "in" : "out", p.name(), p.rate_hz(), p.count());
        out += fmt::format("{} {}/{}/{} {} {} cpu={:.1f}% rss={} build={}{}{}\n", clock, s.scenario(), s.process(),
                           s.component_name(), s.component_type(), stateOf(s, o), s.cpu_percent(),
                           megabytes(s.rss_bytes()), s.build_id() + swapped(s), ports,
                           s.last_error().empty() ? "" : " error=\"" + s.last_error() + "\"");
    }
    return out;
}


int monitor(const MonitorOptions& o)
{
    const int domain = dds::resolveDomain(o.domain, std::nullopt);
    Client client(domain, ClientOptions::withDiscovery()); // the host participants, to know whose status is still to come
    Discovery& discovery = client.discovery();
    StatusWatcher watcher(client);
    if (o.once) {
        // Statuses are TRANSIENT_LOCAL: each host's latest arrives once its writer is matched.
        // Discovery takes from a few hundred ms to seconds on a busy machine, so collect until every
        // host participant discovered (named "smx host <process>") has delivered, at most three
        // times --wait; with no host at all, give up after --wait.
        const auto t0 = std::chrono::steady_clock::now();
        auto lastNew = t0;
        size_t seen = 0, lastHosts = 0;
        for (;;) {
            if (stopSignalWithin(0.1)) break;
            const auto now = std::chrono::steady_clock::now();
            const auto latest = watcher.latest();
            std::set<std::pair<std::string, int32_t>> hosts;
            for (const auto& [key, s] : latest) hosts.insert({s.hostname(), s.pid()});
            size_t hostParticipants = 0;
            for (const auto& [id, name] : discovery.participants()) {
                if (name.rfind(dds::kHostParticipantPrefix, 0) == 0) ++hostParticipants;
            }
            if (latest.size() != seen || hostParticipants != lastHosts) {
                seen = latest.size();
                lastHosts = hostParticipants;
                lastNew = now;
            }
            const double elapsed = std::chrono::duration<double>(now - t0).count();
            const double quiet = std::chrono::duration<double>(now - lastNew).count();
            if (elapsed >= 3 * o.wait) break;
            // Every host discovered has delivered, and no new one for longer than the participants'
            // announcement period (0.5 s, config/dds/smx_qos.xml), in which a missed host re-announces.
            if (hostParticipants > 0 && hosts.size() >= hostParticipants && quiet >= 0.6) break;
            if (elapsed >= o.wait && hostParticipants == 0 && quiet >= 1.0) break; // no host on the domain
        }
        const auto all = watcher.latest();
        if (o.json) {
            nlohmann::json j;
            j["domain"] = domain;
            j["components"] = nlohmann::json::array();
            for (const auto& [key, s] : ordered(all)) j["components"].push_back(statusJson(*s, o.stale));
            std::cout << j.dump(2) << std::endl;
        } else {
            std::cout << (::isatty(1) ? tree(all, o, domain) : lines(all, o)) << std::flush;
        }
        return all.empty() ? kFailure : kOk;
    }
    const bool tty = ::isatty(1) != 0;
    do {
        const auto all = watcher.latest();
        if (o.json) {
            nlohmann::json j = nlohmann::json::array();
            for (const auto& [key, s] : ordered(all)) j.push_back(statusJson(*s, o.stale));
            std::cout << j.dump() << std::endl;
        } else if (tty) {
            std::cout << "\033[H\033[2J" << tree(all, o, domain) << std::flush;
        } else {
            std::cout << lines(all, o) << std::flush;
        }
    } while (!stopSignalWithin(o.period));
    return kOk;
}

} // namespace

void addMonitor(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand(
        "monitor", "Every component on the domain: scenario, process, state, ports, rates, CPU, memory, build");
    static MonitorOptions o;
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_flag("--once", o.once, "print once and exit (exit 1 when no component was seen)");
    cmd->add_flag("--json", o.json, "JSON instead of text (with --once: one document; else one line per refresh)");
    cmd->add_option("--wait", o.wait, "--once: seconds to collect statuses")->default_val(2.0)->check(CLI::Range(0.1, 600.0));
    cmd->add_option("--period", o.period, "seconds between refreshes")->default_val(1.0)->check(CLI::Range(0.1, 3600.0));
    cmd->callback([&status] { status = monitor(o); });
}

} // namespace smx::cli
