// Child processes for the integration tests.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

namespace smx::testing {

// A child process with stdout and stderr going to a log file; SIGKILLed on destruction if alive.
class Child
{
  public:
    Child(const std::vector<std::string>& args, const std::string& logFile);
    ~Child();
    pid_t pid() const { return pid_; }
    void signal(int sig) const;
    // The raw wait status, or nullopt on timeout.
    std::optional<int> wait(std::chrono::milliseconds timeout);
    // The exit code as a shell gives it (128 + the signal when killed by one), or nullopt on timeout.
    std::optional<int> exitCode(std::chrono::milliseconds timeout);
    // Stops it like Ctrl-C does: SIGINT, then exitCode(timeout).
    std::optional<int> interrupt(std::chrono::milliseconds timeout = std::chrono::seconds(10));
    std::string log() const;

  private:
    pid_t pid_ = -1;
    std::string logFile_;
    bool reaped_ = false;
};

struct Result
{
    int exitCode = -1;
    std::string out;  // stdout and stderr together
};
// Runs to completion (killed after `timeout`).
Result runCommand(const std::vector<std::string>& args, std::chrono::milliseconds timeout = std::chrono::seconds(30));

// The repository's examples/ticker_relay.yaml under `smx run` on a domain of its own (log
// /tmp/smx_it_<tag>.log), and `smx topic <command> /examples/relayed --count 4` against it.
struct ExampleRun
{
    explicit ExampleRun(const std::string& tag);
    // `smx topic <command> /examples/relayed` (hz or bw) for four reports: the last one, from its topic
    // name on; throws with that output and the run's log when it failed or printed none.
    std::string lastReport(const std::string& command);

    const int domain;
    Child run;
};

// Until `what` shows in the child's log (polled every 200 ms); false after `timeout`.
bool logShows(const Child& c, const std::string& what, std::chrono::milliseconds timeout);

// The whole of a file ("" when it cannot be read).
std::string readFile(const std::string& file);

// A domain id for one test, distinct per test name so tests do not hear each other.
int testDomain(const std::string& name);
bool alive(pid_t pid);

}  // namespace smx::testing
