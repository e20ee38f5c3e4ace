// The `smx host` processes of one machine: see host_processes.h.
#include "host_processes.h"

#include <fmt/format.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::cli {

using Clock = std::chrono::steady_clock;

std::string describeExit(int status)
{
    if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
    return fmt::format("exited with status {}", WEXITSTATUS(status));
}

RestartPolicy groupPolicy(const Scenario& s, const std::string& group)
{
    RestartPolicy p = RestartPolicy::Never;
    for (const ComponentConfig* c : s.componentsIn(group)) {
        if (c->restart == RestartPolicy::Always) return RestartPolicy::Always;
        if (c->restart == RestartPolicy::OnFailure) p = RestartPolicy::OnFailure;
    }
    return p;
}

void HostProcesses::start(HostSpec spec, const std::string& components)
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = hosts_.begin(); it != hosts_.end(); ++it) {
        if (it->spec.group != spec.group) continue;
        stopOne(*it);
        hosts_.erase(it);
        break;
    }
    Host h;
    h.spec = std::move(spec);
    h.components = components;
    hosts_.push_back(std::move(h));
    spawn(hosts_.back());
}

void HostProcesses::spawn(Host& h)
{
    std::vector<std::string> args = {"/proc/self/exe", "host",   "--scenario", h.spec.scenario, "--process",
                                     h.spec.group,     "--domain", std::to_string(h.spec.domain)};
    for (const std::string& o : h.spec.overrides) args.insert(args.end(), {"--set", o});
    for (const std::string& lib : h.spec.plugins) args.insert(args.end(), {"--plugin", lib});
    std::cout.flush();
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
    if (pid == 0) {
        // Own process group: a terminal's Ctrl-C reaches only its supervisor, which stops hosts in order.
        setpgid(0, 0);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, nullptr);
        // Each host proves the identity of its process group (config/security/smx-security.sh).
        if (std::getenv("SMX_SECURITY")) setenv("SMX_IDENTITY", h.spec.group.c_str(), 1);
        if (!h.spec.cwd.empty() && chdir(h.spec.cwd.c_str()) != 0) _exit(126);
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    h.pid = pid;
    h.started = Clock::now();
    h.restartPending = false;
    say_(fmt::format("started host '{}' (pid {}){}", h.spec.group, pid, h.components.empty() ? "" : ": " + h.components));
}

void HostProcesses::poll()
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (Host& h : hosts_) {
        if (h.pid <= 0) continue;
        int status = 0;
        if (waitpid(h.pid, &status, WNOHANG) != h.pid) continue;
        const bool failed = !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
        const std::string what = fmt::format("host '{}' (pid {}) {}", h.spec.group, h.pid, describeExit(status));
        const pid_t dead = h.pid;
        h.pid = -1;
        const bool restart = h.spec.restart == RestartPolicy::Always || (h.spec.restart == RestartPolicy::OnFailure && failed);
        if (!restart) {
            const std::string line = what + fmt::format("; not restarted (restart: {})", toString(h.spec.restart));
            say_(line);
            if (failed && onFailure_) onFailure_(h.spec.group, dead, line);
            continue;
        }
        // Backoff 0.5 s, 1 s, 2 s ... 8 s; a host that ran 10 s or more starts again from 0.5 s.
        if (Clock::now() - h.started > std::chrono::seconds(10)) h.restarts = 0;
        const double delay = std::min(8.0, 0.5 * double(1 << std::min(h.restarts, 4)));
        ++h.restarts;
        h.restartPending = true;
        h.restartAt = Clock::now() + std::chrono::milliseconds(int(delay * 1000));
        const std::string line = what + fmt::format("; restarting in {:.1f} s (restart {})", delay, h.restarts);
        say_(line);
        if (failed && onFailure_) onFailure_(h.spec.group, dead, line);
    }
    for (Host& h : hosts_) {
        if (h.restartPending && Clock::now() >= h.restartAt) spawn(h);
    }
}

void HostProcesses::stopOne(Host& h)
{
    h.restartPending = false;
    if (h.pid <= 0) return;
    kill(h.pid, SIGTERM);
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::milliseconds(1500);
    pid_t r = 0;
    while ((r = waitpid(h.pid, &status, WNOHANG)) == 0 && Clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (r == 0) {
        kill(h.pid, SIGKILL);
        waitpid(h.pid, &status, 0);
        say_(fmt::format("host '{}' (pid {}) did not stop within 1.5 s; killed", h.spec.group, h.pid));
    } else {
        say_(fmt::format("host '{}' (pid {}) {}", h.spec.group, h.pid, describeExit(status)));
    }
    h.pid = -1;
}

bool HostProcesses::stop(const std::string& group)
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = hosts_.begin(); it != hosts_.end(); ++it) {
        if (it->spec.group != group) continue;
        stopOne(*it);
        hosts_.erase(it);
        return true;
    }
    return false;
}

void HostProcesses::stopAll()
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = hosts_.rbegin(); it != hosts_.rend(); ++it) stopOne(*it);
    hosts_.clear();
}

bool HostProcesses::anyAlive() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    for (const Host& h : hosts_) {
        if (h.pid > 0 || h.restartPending) return true;
    }
    return false;
}

std::vector<std::pair<std::string, pid_t>> HostProcesses::list() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::pair<std::string, pid_t>> out;
    for (const Host& h : hosts_) out.emplace_back(h.spec.group, h.pid);
    return out;
}

}  // namespace smx::cli
