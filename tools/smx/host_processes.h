// The `smx host` processes of one machine: started (each in its own process group), reaped,
// restarted per their restart policy with a backoff, stopped in reverse order. `smx run` keeps its
// local process groups here, `smx agent` the ones it is asked to run. Thread-safe.
#pragma once

#include <smx/scenario.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <string>
#include <sys/types.h>
#include <vector>

namespace smx::cli {

struct HostSpec
{
    std::string group;                   // the process group
    std::string scenario;                // the scenario file, as the host will open it
    std::vector<std::string> overrides;  // --set
    std::vector<std::string> plugins;    // --plugin
    int domain = 0;
    RestartPolicy restart = RestartPolicy::Never;
    std::string cwd;                     // where it runs (empty: here); relative paths in properties are from there
};

// "exited with status 1", "killed by signal 9 (Killed)".
std::string describeExit(int status);
// The strictest policy among the group's components.
RestartPolicy groupPolicy(const Scenario& s, const std::string& group);

class HostProcesses
{
  public:
    // `say` gets one line per event (started, exited, restarting, stopped).
    explicit HostProcesses(std::function<void(const std::string&)> say) : say_(std::move(say)) {}
    ~HostProcesses() { stopAll(); }

    // Starts it; a group already there is stopped first. With $SMX_SECURITY set the host proves the
    // identity of its group.
    void start(HostSpec spec, const std::string& components = "");
    // SIGTERM, 1.5 s, then SIGKILL; false when the group is not here.
    bool stop(const std::string& group);
    void stopAll();
    // Reaps exited hosts and restarts those due.
    void poll();
    // Called (under the lock of poll) for a host that ended with a failure: its group, pid and what
    // happened ("host 'x' (pid N) killed by signal 9; restarting in 0.5 s (restart 1)").
    void onFailure(std::function<void(const std::string&, pid_t, const std::string&)> fn) { onFailure_ = std::move(fn); }
    bool anyAlive() const;
    // (group, pid) of every host, pid -1 while one waits for its restart.
    std::vector<std::pair<std::string, pid_t>> list() const;

  private:
    struct Host
    {
        HostSpec spec;
        std::string components;
        pid_t pid = -1;
        int restarts = 0;
        std::chrono::steady_clock::time_point started, restartAt;
        bool restartPending = false;
    };
    void spawn(Host& h);           // with mutex_ held
    void stopOne(Host& h);         // with mutex_ held

    std::function<void(const std::string&)> say_;
    std::function<void(const std::string&, pid_t, const std::string&)> onFailure_;
    mutable std::mutex mutex_;
    std::vector<Host> hosts_;
};

}  // namespace smx::cli
