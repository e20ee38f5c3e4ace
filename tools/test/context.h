// What the steps of a running script share: the DDS participant on the script's domain, the
// components' statuses, discovery, the message codec, background processes, watches and results.
#pragma once

#include "script.h"

#include <smx/client.h>
#include <smx/msg_yaml.h>
#include <smx/status_watcher.h>


#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <sys/types.h>
#include <vector>

namespace smx::test {

using Clock = std::chrono::steady_clock;

// Writers and readers per topic, from DDS discovery (every participant on the domain, this one too).
// A background process (`smx run`, `smx record`) in its own process group, output to a log file.
struct Background
{
    std::string name;
    std::string what;      // "launch", "record"
    pid_t pid = -1;
    std::string log;
    bool exited = false;
    bool stopped = false;  // by a stop step or at the end (not a death to report)
    int status = 0;        // wait status, when exited
    std::vector<std::string> components; // launch: the components it runs
    bool endsByItself = false;  // launch: its scenario's end_when_done applies; exit 0 is no death
};

class Watch; // watch.h

struct Context
{
    Context(const Script& s, Vars& v, int domain);
    ~Context();

    const Script& script;
    Vars& vars;
    int domain;
    Client client;  // with discovery
    Discovery& graph; // topics, types and endpoints from DDS discovery
    StatusWatcher status;
    msgyaml::Schema schema;
    std::vector<Background> background;
    std::map<std::string, std::unique_ptr<Watch>> watches;
    std::map<std::string, int> ownReaders; // topic -> readers of this process (watches)

    Background* findBackground(const std::string& name);
    // Reaps background processes that exited; the first launch found dead, or nullptr.
    const Background* deadLaunch();
    // SIGINT, up to `graceS` to exit, then SIGKILL to its process group.
    void stop(Background& b, double graceS);
    void stopAll();
    // Every component of the launches (for `wait: {components: all}`).
    std::vector<std::string> launchedComponents() const;
    // The type of a topic: `type` if given, else from a discovered writer (waiting until `deadline`).
    const msg::MessageType* topicType(const std::string& topic, const std::string& type, Clock::time_point deadline,
                                      std::string* why);
};

// The outcome of one step.
struct Outcome
{
    bool ok = false;
    std::string detail; // measured values, shown either way
    std::string why;    // on failure
};

// Waits on `cv` until `done()` or `deadline`, waking at least every 100 ms to see whether a launch
// died (then fails with its log). Returns done().
bool waitUntil(Context& ctx, std::unique_lock<std::mutex>& lock, std::condition_variable& cv,
               const std::function<bool()>& done, Clock::time_point deadline, std::string* why);

double secondsSince(Clock::time_point t);
std::string tail(const std::string& file, size_t lines);

}  // namespace smx::test

namespace smx::test {

// Starts `argv` in its own process group with stdout and stderr appended to `log`, in `cwd`
// (empty: this one). Throws std::runtime_error when it cannot fork.
pid_t spawn(const std::vector<std::string>& argv, const std::string& log, const std::string& cwd,
            const std::vector<std::pair<std::string, std::string>>& env = {});
// A readable exit: "exit 0", "killed by SIGKILL".
std::string describeStatus(int status);

}  // namespace smx::test
