// smx run: validates a scenario, starts one `smx host` per process group, shows the components'
// states, restarts hosts per their restart policy, and stops everything in reverse order.
#include "common.h"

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

struct HostProcess
{
    std::string group;
    RestartPolicy restart = RestartPolicy::Never;
    pid_t pid = -1;
    int restarts = 0;
    Clock::time_point started;
    Clock::time_point restartAt;  // pending restart when pid < 0 and restartPending
    bool restartPending = false;
};

struct RunOptions
{
    std::string file;
    std::vector<std::string> overrides;
    std::optional<int> domain;
    std::vector<std::string> processes;  // --processes: only these groups (empty: all)
    std::string secure;                  // --secure DIR: DDS Security with the files made for the scenario
};

// The strictest policy among the group's components.
RestartPolicy groupPolicy(const Scenario& s, const std::string& group)
{
    RestartPolicy p = RestartPolicy::Never;
    for (const ComponentConfig* c : s.componentsIn(group)) {
        if (c->restart == RestartPolicy::Always) return RestartPolicy::Always;
        if (c->restart == RestartPolicy::OnFailure) p = RestartPolicy::OnFailure;
    }
    return p;
}

std::string describeExit(int status)
{
    if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
    return fmt::format("exited with status {}", WEXITSTATUS(status));
}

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
    void spawn(HostProcess& h);
    void reap();
    void restartDue();
    void stopAll();
    void printStatus(const msg::ComponentStatus& st);
    bool anyAlive() const;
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
    std::vector<HostProcess> hosts_;
    std::mutex printMutex_;
    std::map<std::string, std::pair<std::string, int32_t>> shown_;  // component -> (state, pid)
    Clock::time_point start_ = Clock::now();
    bool allConnectedSaid_ = false;
};

void Supervisor::spawn(HostProcess& h)
{
    std::vector<std::string> args = {"/proc/self/exe", "host", "--scenario", options_.file, "--process", h.group,
                                     "--domain", std::to_string(domain_)};
    for (const std::string& o : options_.overrides) args.insert(args.end(), {"--set", o});
    for (const std::string& lib : librariesOf(scenario_)) args.insert(args.end(), {"--plugin", lib});
    std::cout.flush();
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
    if (pid == 0) {
        // Own process group: a terminal's Ctrl-C reaches only `smx run`, which stops hosts in order.
        setpgid(0, 0);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, nullptr);
        // Each host proves the identity of its process group (config/security/smx-security.sh).
        if (std::getenv("SMX_SECURITY")) setenv("SMX_IDENTITY", h.group.c_str(), 1);
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    h.pid = pid;
    h.started = Clock::now();
    h.restartPending = false;
    std::string names;
    for (const ComponentConfig* c : scenario_.componentsIn(h.group)) names += (names.empty() ? "" : ", ") + c->name;
    say(fmt::format("started host '{}' (pid {}): {}", h.group, pid, names));
}

bool Supervisor::anyAlive() const
{
    for (const HostProcess& h : hosts_) {
        if (h.pid > 0 || h.restartPending) return true;
    }
    return false;
}

void Supervisor::reap()
{
    for (HostProcess& h : hosts_) {
        if (h.pid <= 0) continue;
        int status = 0;
        if (waitpid(h.pid, &status, WNOHANG) != h.pid) continue;
        bool failed = !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        std::string what = fmt::format("host '{}' (pid {}) {}", h.group, h.pid, describeExit(status));
        h.pid = -1;
        bool restart = h.restart == RestartPolicy::Always || (h.restart == RestartPolicy::OnFailure && failed);
        if (!restart) {
            say(what + fmt::format("; not restarted (restart: {})", toString(h.restart)));
            continue;
        }
        // Backoff 0.5 s, 1 s, 2 s ... 8 s; a host that ran 10 s or more starts again from 0.5 s.
        if (Clock::now() - h.started > std::chrono::seconds(10)) h.restarts = 0;
        double delay = std::min(8.0, 0.5 * double(1 << std::min(h.restarts, 4)));
        ++h.restarts;
        h.restartPending = true;
        h.restartAt = Clock::now() + std::chrono::milliseconds(int(delay * 1000));
        say(what + fmt::format("; restarting in {:.1f} s (restart {})", delay, h.restarts));
    }
}

void Supervisor::restartDue()
{
    for (HostProcess& h : hosts_) {
        if (h.restartPending && Clock::now() >= h.restartAt) spawn(h);
    }
}

void Supervisor::stopAll()
{
    auto t0 = Clock::now();
    for (auto it = hosts_.rbegin(); it != hosts_.rend(); ++it) {
        HostProcess& h = *it;
        h.restartPending = false;
        if (h.pid <= 0) continue;
        kill(h.pid, SIGTERM);
        int status = 0;
        auto deadline = Clock::now() + std::chrono::milliseconds(1500);
        pid_t r = 0;
        while ((r = waitpid(h.pid, &status, WNOHANG)) == 0 && Clock::now() < deadline) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (r == 0) {
            kill(h.pid, SIGKILL);
            waitpid(h.pid, &status, 0);
            say(fmt::format("host '{}' (pid {}) did not stop within 1.5 s; killed", h.group, h.pid));
        } else {
            say(fmt::format("host '{}' (pid {}) {}", h.group, h.pid, describeExit(status)));
        }
        h.pid = -1;
    }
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
    say(fmt::format("scenario '{}' ({}): {} components in {} processes, domain {}", scenario_.name, options_.file,
                    components_.size(), groups_.size(), domain_));
    for (const std::string& g : groups_) {
        HostProcess h;
        h.group = g;
        h.restart = groupPolicy(scenario_, g);
        hosts_.push_back(h);
    }
    for (HostProcess& h : hosts_) spawn(h);

    sigset_t stopSignals;
    sigemptyset(&stopSignals);
    sigaddset(&stopSignals, SIGINT);
    sigaddset(&stopSignals, SIGTERM);
    timespec tick{0, 20 * 1000 * 1000};
    while (true) {
        int sig = sigtimedwait(&stopSignals, nullptr, &tick);
        if (sig == SIGINT || sig == SIGTERM) {
            say(fmt::format("stopping ({})", sig == SIGINT ? "SIGINT" : "SIGTERM"));
            stopAll();
            return kOk;
        }
        reap();
        restartDue();
        if (!anyAlive()) {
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
    cmd->callback([&status] {
        if (!options.secure.empty()) {
            std::error_code ec;
            const std::string dir = std::filesystem::absolute(options.secure, ec).string();
            setenv("SMX_SECURITY", dir.c_str(), 1);
            setenv("SMX_IDENTITY", "monitor", 0);
            try {
                (void)dds::securityProperties(dds::securityFromEnvironment());
            } catch (const std::exception& e) {
                std::cerr << "smx run: --secure: " << e.what() << "\n";
                status = kBadInput;
                return;
            }
        }
        loadPluginsOrWarn();
        auto s = loadScenarioOrReport(options.file, options.overrides);
        if (!s) {
            status = kBadInput;
            return;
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
                    std::cerr << "smx run: --secure: process group '" << g << "': " << e.what() << "\n";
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
