// smx run: validates a scenario, starts one `smx host` per process group, shows the components'
// states, restarts hosts per their restart policy, and stops everything in reverse order.
#include "common.h"
#include "control_client.h"
#include "host_processes.h"

#include <smx/dds.h>
#include <smx/status_watcher.h>

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <csignal>
#include <cstring>
#include <iostream>
#include <mutex>
#include <set>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct RunOptions
{
    std::string file;
    std::vector<std::string> overrides;
    std::optional<int> domain;
    std::vector<std::string> processes;  // --processes: only these groups (empty: all)
    std::string secure;                  // --secure DIR: DDS Security with the files made for the scenario
    std::string discoveryServer;         // --discovery-server LIST
};

class Supervisor
{
  public:
    Supervisor(const Scenario& s, const RunOptions& o, int domain) : scenario_(s), options_(o), domain_(domain)
    {
        for (const std::string& g : s.processes()) {
            if (!o.processes.empty() && std::find(o.processes.begin(), o.processes.end(), g) == o.processes.end()) continue;
            groups_.push_back(g);
            for (const ComponentConfig* c : s.componentsIn(g)) components_.insert(c->name);
        }
    }

    int run();

  private:
    // Process groups on another host (`hosts:`): started and stopped by that host's `smx agent`.
    bool startRemote(dds::Participant& participant);
    void stopRemote(dds::Participant& participant);
    void stopAll(dds::Participant& participant);
    void printStatus(const msg::ComponentStatus& st);
    void say(const std::string& line)
    {
        std::lock_guard<std::mutex> lock(printMutex_);
        std::cout << "smx: " << line << std::endl;
    }

    const Scenario& scenario_;
    const RunOptions& options_;
    int domain_;
    std::vector<std::string> groups_;   // the process groups run (--processes, else all)
    std::set<std::string> components_;  // their components
    std::mutex printMutex_;
    HostProcesses local_{[this](const std::string& line) { say(line); }};
    std::vector<std::string> remote_;   // groups started through agents, in order
    std::map<std::string, std::pair<std::string, int32_t>> shown_;  // component -> (state, pid)
    Clock::time_point start_ = Clock::now();
    bool allConnectedSaid_ = false;
};

bool Supervisor::startRemote(dds::Participant& participant)
{
    std::error_code ec;
    const std::string file = std::filesystem::absolute(options_.file, ec).string();
    const std::string cwd = std::filesystem::current_path(ec).string();
    for (const std::string& g : groups_) {
        auto host = scenario_.hostOf.find(g);
        if (host == scenario_.hostOf.end()) continue;
        msg::Control c;
        c.target("agent/" + host->second);
        c.command("start");
        auto arg = [&](const std::string& k, const std::string& v) {
            msg::KeyValue kv;
            kv.key(k);
            kv.value(v);
            c.args().push_back(kv);
        };
        arg("scenario", file);
        arg("process", g);
        arg("domain", std::to_string(domain_));
        arg("restart", toString(groupPolicy(scenario_, g)));
        arg("cwd", cwd);
        for (const std::string& o : options_.overrides) arg("set", o);
        for (const std::string& lib : librariesOf(scenario_)) arg("plugin", lib);
        const std::optional<msg::ControlReply> reply = controlRequest(participant, c, 15.0);
        if (!reply) {
            say(fmt::format("host '{}' (process group '{}'): no `smx agent --name {}` answered on domain {} in 15 s",
                            host->second, g, host->second, domain_));
            return false;
        }
        if (!reply->ok()) {
            say(fmt::format("host '{}' refused process group '{}': {}", host->second, g, reply->message()));
            return false;
        }
        remote_.push_back(g);
        say(fmt::format("host '{}': {}", host->second, reply->message()));
    }
    return true;
}

void Supervisor::stopRemote(dds::Participant& participant)
{
    for (auto it = remote_.rbegin(); it != remote_.rend(); ++it) {
        const std::string& host = scenario_.hostOf.at(*it);
        msg::Control c;
        c.target("agent/" + host);
        c.command("stop");
        msg::KeyValue kv;
        kv.key("process");
        kv.value(*it);
        c.args().push_back(kv);
        // 10 s: a link just back needs its participants found again before the request reaches the agent.
        constexpr double kStopTimeoutS = 10.0;
        const std::optional<msg::ControlReply> reply = controlRequest(participant, c, kStopTimeoutS);
        say(reply ? fmt::format("host '{}': {}", host, reply->message())
                  : fmt::format("host '{}': no answer in {:.0f} s to stopping process group '{}' (the link is down?)",
                                host, kStopTimeoutS, *it));
    }
    remote_.clear();
}

void Supervisor::stopAll(dds::Participant& participant)
{
    const auto t0 = Clock::now();
    stopRemote(participant);
    local_.stopAll();
    say(fmt::format("stopped in {:.2f} s", std::chrono::duration<double>(Clock::now() - t0).count()));
}

void Supervisor::printStatus(const msg::ComponentStatus& st)
{
    if (st.scenario() != scenario_.name || !components_.count(st.component_name())) return;
    std::lock_guard<std::mutex> lock(printMutex_);
    auto& shown = shown_[st.component_name()];
    if (shown.first == st.state() && shown.second == st.pid()) return;
    shown = {st.state(), st.pid()};
    std::cout << fmt::format("smx: {:<16} {:<18} [{} pid {}] {}{}", st.component_name(), st.component_type(),
                             st.process(), st.pid(), st.state(), st.last_error().empty() ? "" : ": " + st.last_error())
              << std::endl;
    size_t connected = 0;
    for (const auto& [name, s] : shown_) connected += s.first == "connected";
    if (!allConnectedSaid_ && connected == components_.size()) {
        allConnectedSaid_ = true;
        std::cout << fmt::format("smx: all {} components connected in {:.2f} s", connected,
                                 std::chrono::duration<double>(Clock::now() - start_).count())
                  << std::endl;
    }
}

int Supervisor::run()
{
    dds::Participant participant(domain_);
    StatusWatcher watcher(participant);
    watcher.onStatus([this](const msg::ComponentStatus& st) { printStatus(st); });
    // A host that dies cannot say so: smx run says "failed" for its components (their last status,
    // with what happened as the error), which monitors and dashboards show until the restart reports.
    // Not under DDS Security, where smx run's identity only reads the monitoring topics.
    dds::fdds::DataWriter* failures = nullptr;
    if (!participant.secure())
        failures = participant.createWriter(dds::kStatusTopic, msg::typeOf<msg::ComponentStatus>(), dds::kStatusWriterProfile);
    uint64_t failureSeq = 0;
    local_.onFailure([&](const std::string& group, pid_t pid, const std::string& what) {
        if (!failures) return;
        for (auto [name, st] : watcher.latest()) {
            if (st.process() != group || st.pid() != pid || st.state() == "exited") continue;
            st.header().source("smx run");
            st.header().seq(++failureSeq);
            st.header().stamp_ns(msg::nowNs());
            st.state("failed");
            st.last_error(what);
            failures->write(&st);
        }
    });
    struct Forget
    {
        HostProcesses& hosts;
        dds::Participant& participant;
        dds::fdds::DataWriter* writer;
        ~Forget()
        {
            hosts.onFailure(nullptr);
            if (writer) participant.deleteWriter(writer);
        }
    } forget{local_, participant, failures};
    say(fmt::format("scenario '{}' ({}): {} components in {} processes, domain {}", scenario_.name, options_.file,
                    components_.size(), groups_.size(), domain_));
    for (const std::string& g : groups_) {
        if (scenario_.hostOf.count(g)) continue;
        HostSpec h;
        h.group = g;
        h.scenario = options_.file;
        h.overrides = options_.overrides;
        h.plugins = librariesOf(scenario_);
        h.domain = domain_;
        h.restart = groupPolicy(scenario_, g);
        std::string names;
        for (const ComponentConfig* c : scenario_.componentsIn(g)) names += (names.empty() ? "" : ", ") + c->name;
        local_.start(std::move(h), names);
    }
    if (!startRemote(participant)) {
        stopAll(participant);
        return kFailure;
    }

    sigset_t stopSignals;
    sigemptyset(&stopSignals);
    sigaddset(&stopSignals, SIGINT);
    sigaddset(&stopSignals, SIGTERM);
    timespec tick{0, 20 * 1000 * 1000};
    while (true) {
        int sig = sigtimedwait(&stopSignals, nullptr, &tick);
        if (sig == SIGINT || sig == SIGTERM) {
            say(fmt::format("stopping ({})", sig == SIGINT ? "SIGINT" : "SIGTERM"));
            stopAll(participant);
            return kOk;
        }
        local_.poll();
        if (remote_.empty() && !local_.anyAlive()) {
            say("every host has exited");
            return kFailure;
        }
    }
}

}  // namespace

void addRun(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("run", "Validate a scenario, start its processes, stop them on Ctrl-C");
    static RunOptions options;
    cmd->add_option("scenario", options.file, "scenario YAML file")->required();
    cmd->add_option("--set", options.overrides, "override a property: <component>.<property>=<value>");
    cmd->add_option("--domain", options.domain, "DDS domain id (default: $SMX_DOMAIN, then the scenario's, then 0)");
    cmd->add_option("--processes", options.processes, "run only these process groups (comma-separated)")
        ->delimiter(',');
    cmd->add_option("--secure", options.secure,
                    "DDS Security: authentication, encryption and access control with the identities and signed "
                    "documents in DIR (config/security/smx-security.sh <scenario> DIR); hosts prove their process "
                    "group, smx run the identity 'monitor'");
    addDiscoveryServerOption(cmd, options.discoveryServer);
    cmd->callback([&status] {
        if (!checkZeroCopyEnvironment("smx run") || !applyDiscoveryServer("smx run", options.discoveryServer)) {
            status = kBadInput;
            return;
        }
        loadPluginsOrWarn();
        auto s = loadScenarioOrReport(options.file, options.overrides);
        if (!s) {
            status = kBadInput;
            return;
        }
        // --secure DIR, else the scenario's `security:`; where a file is missing, say which of the two.
        std::string where = "smx run: --secure: ";
        if (options.secure.empty() && !s->security.empty()) {
            options.secure = s->security;
            where = fmt::format("{}:{}:{}: security: ", s->securityAt.file, s->securityAt.line, s->securityAt.column);
        }
        if (!options.secure.empty()) {
            std::error_code ec;
            const std::string dir = std::filesystem::absolute(options.secure, ec).string();
            setenv("SMX_SECURITY", dir.c_str(), 1);
            setenv("SMX_IDENTITY", "monitor", 0);
            try {
                (void)dds::securityProperties(dds::securityFromEnvironment());
            } catch (const std::exception& e) {
                std::cerr << where << e.what() << "\n";
                status = kBadInput;
                return;
            }
            if (!s->hostOf.empty()) {
                std::cerr << where << "hosts: and DDS Security together are not supported yet (`smx agent` has no "
                                      "identity of its own); run the scenario without security, or without hosts:\n";
                status = kBadInput;
                return;
            }
        }
        const std::vector<std::string> groups = s->processes();
        for (const std::string& p : options.processes) {
            if (std::find(groups.begin(), groups.end(), p) != groups.end()) continue;
            std::string all;
            for (const std::string& g : groups) all += (all.empty() ? "" : ", ") + g;
            std::cerr << fmt::format("{}: --processes: unknown process group '{}' (groups: {})\n", options.file, p, all);
            status = kBadInput;
            return;
        }
        if (!options.secure.empty()) {
            for (const std::string& g : groups) {
                try {
                    (void)dds::securityProperties(dds::Security{std::getenv("SMX_SECURITY"), g});
                } catch (const std::exception& e) {
                    std::cerr << where << "process group '" << g << "': " << e.what() << "\n";
                    status = kBadInput;
                    return;
                }
            }
        }
        Supervisor supervisor(*s, options, dds::resolveDomain(options.domain, s->domain));
        status = supervisor.run();
    });
}

}  // namespace smx::cli
