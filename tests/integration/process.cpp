#include "process.h"

#include <csignal>
#include <fcntl.h>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::testing {

namespace {

pid_t spawn(const std::vector<std::string>& args, const std::string& logFile)
{
    // Emptied here, before the fork: a test reading the log right after the spawn must not find the
    // previous run's lines (a secure test once took an old "done after 3 pushes" for this run's).
    if (int fd = open(logFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644); fd >= 0) close(fd);
    pid_t pid = fork();
    if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        int fd = open(logFile.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        dup2(fd, 1);
        dup2(fd, 2);
        std::vector<char*> argv;
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    return pid;
}

std::optional<int> waitFor(pid_t pid, std::chrono::milliseconds timeout)
{
    auto deadline = std::chrono::steady_clock::now() + timeout;
    int status = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        if (waitpid(pid, &status, WNOHANG) == pid) return status;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
}


}  // namespace

std::string readFile(const std::string& file)
{
    std::ifstream in(file);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

Child::Child(const std::vector<std::string>& args, const std::string& logFile)
    : pid_(spawn(args, logFile)), logFile_(logFile)
{
}

Child::~Child()
{
    if (!reaped_ && pid_ > 0) {
        // `smx run` stops its hosts on SIGTERM; SIGKILL only if that does not work.
        kill(pid_, SIGTERM);
        if (!waitFor(pid_, std::chrono::seconds(3))) {
            kill(pid_, SIGKILL);
            waitpid(pid_, nullptr, 0);
        }
    }
}

void Child::signal(int sig) const { kill(pid_, sig); }

std::optional<int> Child::wait(std::chrono::milliseconds timeout)
{
    auto s = waitFor(pid_, timeout);
    if (s) reaped_ = true;
    return s;
}

std::optional<int> Child::exitCode(std::chrono::milliseconds timeout)
{
    const auto s = wait(timeout);
    if (!s) return std::nullopt;
    return WIFEXITED(*s) ? WEXITSTATUS(*s) : 128 + WTERMSIG(*s);
}

std::optional<int> Child::interrupt(std::chrono::milliseconds timeout)
{
    signal(SIGINT);
    return exitCode(timeout);
}

std::string Child::log() const { return readFile(logFile_); }

ExampleRun::ExampleRun(const std::string& tag)
    : domain(testDomain(tag)),
      run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--domain", std::to_string(domain)},
          "/tmp/smx_it_" + tag + ".log")
{
}

std::string ExampleRun::lastReport(const std::string& command)
{
    const Result r = runCommand(
        {SMX_BIN, "topic", command, "/examples/relayed", "--domain", std::to_string(domain), "--count", "4"},
        std::chrono::seconds(60));
    const std::string start = "/examples/relayed: " + std::string(command == "bw" ? "received" : "rate");
    const size_t at = r.out.rfind(start);
    if (r.exitCode != 0 || at == std::string::npos)
        throw std::runtime_error("smx topic " + command + ": exit " + std::to_string(r.exitCode) + ", no line '" + start +
                                 "' in its output:\n" + r.out + "\nthe run's log:\n" + run.log());
    return r.out.substr(at);
}

Result runCommand(const std::vector<std::string>& args, std::chrono::milliseconds timeout)
{
    std::string log = "/tmp/smx_cmd_" + std::to_string(getpid()) + ".log";
    Child c(args, log);
    Result r;
    if (auto code = c.exitCode(timeout)) r.exitCode = *code;
    r.out = readFile(log);
    unlink(log.c_str());
    return r;
}

bool logShows(const Child& c, const std::string& what, std::chrono::milliseconds timeout)
{
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (c.log().find(what) != std::string::npos) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return false;
}

int testDomain(const std::string& name) { return 100 + static_cast<int>(std::hash<std::string>{}(name) % 100); }

bool alive(pid_t pid) { return kill(pid, 0) == 0; }

}  // namespace smx::testing
