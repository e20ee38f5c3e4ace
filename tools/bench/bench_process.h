// Shared by the benchmarks (smx_bench_transport, smx_bench_perception): child processes with their
// own log file, waiting on them, and the statistics the tables print.
#pragma once

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace smx::bench {

using Clock = std::chrono::steady_clock;

inline double seconds(Clock::duration d)
{
    return std::chrono::duration<double>(d).count();
}
inline double millis(Clock::duration d)
{
    return std::chrono::duration<double, std::milli>(d).count();
}

// A child process: own log file, PR_SET_PDEATHSIG, stopped when the handle goes away.
class Child
{
  public:
    Child(std::string name, pid_t pid, std::string log) : name_(std::move(name)), pid_(pid), log_(std::move(log)) {}
    // SIGTERM first, so that its participant removes its shared-memory segment; SIGKILL after 2 s.
    ~Child() { stop(SIGTERM, std::chrono::seconds(2)); }
    Child(const Child&) = delete;
    Child& operator=(const Child&) = delete;

    pid_t pid() const { return pid_; }
    const std::string& name() const { return name_; }
    const std::string& log() const { return log_; }
    int status() const { return status_; }

    bool alive()
    {
        if (reaped_) return false;
        int st = 0;
        pid_t r = waitpid(pid_, &st, WNOHANG);
        if (r == pid_ || (r < 0 && errno == ECHILD)) {
            reaped_ = true;
            status_ = st;
            return false;
        }
        return true;
    }

    // Sends `sig`, waits up to `timeout` for the exit; SIGKILL after that. True when it exited in time.
    bool stop(int sig, std::chrono::milliseconds timeout, Clock::duration* took = nullptr)
    {
        if (!alive()) return true;
        const auto t0 = Clock::now();
        kill(pid_, sig);
        while (Clock::now() - t0 < timeout) {
            if (!alive()) {
                if (took) *took = Clock::now() - t0;
                return true;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        }
        if (took) *took = Clock::now() - t0;
        kill(pid_, SIGKILL);
        waitpid(pid_, &status_, 0);
        reaped_ = true;
        return false;
    }

    std::string describeExit() const
    {
        if (!reaped_) return "running";
        if (WIFSIGNALED(status_)) return fmt::format("killed by signal {}", WTERMSIG(status_));
        return fmt::format("exit status {}", WEXITSTATUS(status_));
    }

    // The last lines of its log, for error messages.
    std::string logTail(int lines = 15) const
    {
        std::ifstream in(log_);
        std::vector<std::string> all;
        for (std::string l; std::getline(in, l);)
            all.push_back(l);
        std::string out;
        for (size_t i = all.size() > size_t(lines) ? all.size() - lines : 0; i < all.size(); ++i)
            out += "    | " + all[i] + "\n";
        return out;
    }

  private:
    std::string name_;
    pid_t pid_;
    std::string log_;
    int status_ = 0;
    bool reaped_ = false;
};

// Starts `args` (args[0] a path) with stdout and stderr appended to `log`; `deathSignal` reaches it
// when this process dies.
inline std::unique_ptr<Child> spawn(const std::string& name, std::vector<std::string> args, const std::string& log,
                                    int deathSignal)
{
    std::vector<char*> argv;
    for (std::string& a : args)
        argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = getpid();
    std::cout.flush();
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + strerror(errno));
    if (pid == 0) {
        // Only async-signal-safe calls until exec: the parent has DDS threads.
        prctl(PR_SET_PDEATHSIG, deathSignal);
        if (getppid() != parent) _exit(126);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, nullptr);
        int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        int in = open("/dev/null", O_RDONLY);
        if (in >= 0) {
            dup2(in, 0);
            close(in);
        }
        execv(argv[0], argv.data());
        _exit(127);
    }
    return std::make_unique<Child>(name, pid, log);
}

inline std::string selfExe()
{
    char buf[PATH_MAX] = {};
    ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
    if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
    return std::string(buf, static_cast<size_t>(n));
}

// Waits until `ready()` or the child dies or `timeout`; throws with the child's log on failure.
inline void waitUntil(const std::function<bool()>& ready, Child& child, std::chrono::milliseconds timeout,
                      const std::string& what)
{
    const auto deadline = Clock::now() + timeout;
    while (!ready()) {
        if (!child.alive()) {
            throw std::runtime_error(fmt::format("the child process ended ({}) while waiting for {}; its log {}:\n{}",
                                                 child.describeExit(), what, child.log(), child.logTail()));
        }
        if (Clock::now() > deadline) {
            throw std::runtime_error(
                fmt::format("timed out after {} s waiting for {}", timeout.count() / 1000.0, what));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
}

// Minor page faults so far: of the calling thread, or of a whole process (/proc/<pid>/stat).
inline long threadMinorFaults()
{
    rusage u{};
    getrusage(RUSAGE_THREAD, &u);
    return u.ru_minflt;
}
inline long processMinorFaults(pid_t pid)
{
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string line;
    std::getline(in, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) return -1;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 10 && rest >> field; ++i) { // field 10: minflt
        if (i == 10) return std::stol(field);
    }
    return -1;
}

// ---------------------------------------------------------------------------------------------
// Statistics.

// Nearest-rank percentile, p in 0..100.
inline double percentile(std::vector<double> v, double p)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * v.size()));
    return v[std::clamp<size_t>(rank, 1, v.size()) - 1];
}

inline double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

// The end of a benchmark run: its temporary folder `tmp` kept (and said, with `what` it holds) when
// a target failed or --keep-temp asked for it, removed otherwise; the exit status (1: failed).
inline int finishRun(bool failed, bool keep, const std::string& tmp, const std::string& what)
{
    if (failed || keep) {
        std::cout << "\n" << what << " kept in " << tmp << "\n";
    } else {
        std::error_code ec;
        std::filesystem::remove_all(tmp, ec);
    }
    return failed ? 1 : 0;
}

} // namespace smx::bench
