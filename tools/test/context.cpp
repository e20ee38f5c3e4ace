#include "context.h"

#include "watch.h"

#include <smx/idl_text.h>

#include <fmt/format.h>

#include <csignal>
#include <iostream>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <sstream>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::test {

Context::Context(const Script& s, Vars& v, int d)
    : script(s), vars(v), domain(d), client(d, ClientOptions::withDiscovery()),
      graph(client.discovery()), status(client), schema(msgyaml::Schema::parse(msg::kIdlText))
{
}

Context::~Context()
{
    watches.clear();
    stopAll();
}

Background* Context::findBackground(const std::string& name)
{
    for (Background& b : background) {
        if (b.name == name) return &b;
    }
    return nullptr;
}

const Background* Context::deadLaunch()
{
    for (Background& b : background) {
        if (!b.exited && b.pid > 0 && waitpid(b.pid, &b.status, WNOHANG) == b.pid) b.exited = true;
    }
    for (const Background& b : background) {
        if (b.exited && !b.stopped && b.what == "launch" &&
            !(b.endsByItself && WIFEXITED(b.status) && WEXITSTATUS(b.status) == 0))
            return &b;
    }
    return nullptr;
}

void Context::stop(Background& b, double graceS)
{
    if (b.exited || b.pid <= 0) return;
    b.stopped = true;
    ::kill(b.pid, SIGINT);
    const auto deadline = Clock::now() + std::chrono::milliseconds(int(graceS * 1000));
    while (Clock::now() < deadline) {
        if (waitpid(b.pid, &b.status, WNOHANG) == b.pid) {
            b.exited = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    // Whatever is left of its process group (hosts start their own groups and die with smx run).
    ::kill(-b.pid, SIGKILL);
    if (!b.exited) {
        waitpid(b.pid, &b.status, 0);
        b.exited = true;
    }
}

void Context::stopAll()
{
    // In reverse order: what was started last (recorders, later launches) stops first.
    for (auto it = background.rbegin(); it != background.rend(); ++it) stop(*it, 10.0);
}

std::vector<std::string> Context::launchedComponents() const
{
    std::vector<std::string> all;
    for (const Background& b : background) all.insert(all.end(), b.components.begin(), b.components.end());
    return all;
}

const msg::MessageType* Context::topicType(const std::string& topic, const std::string& type,
                                           Clock::time_point deadline, std::string* why)
{
    std::string name = type;
    if (name.empty()) {
        TopicInfo t;
        graph.waitFor(topic, [&](const TopicInfo& g) { return !g.writers.empty() && !g.types.empty(); }, deadline);
        t = graph.topic(topic);
        if (t.writers.empty() || t.types.empty()) {
            *why = fmt::format("no publisher of '{}' on domain {} (give `type:` to wait for one later)", topic, domain);
            return nullptr;
        }
        name = *t.types.begin();
    }
    const msg::MessageType* mt = msg::findType(name);
    if (!mt) *why = fmt::format("'{}' is not an smx message type", name);
    return mt;
}

bool waitUntil(Context& ctx, std::unique_lock<std::mutex>& lock, std::condition_variable& cv,
               const std::function<bool()>& done, Clock::time_point deadline, std::string* why)
{
    while (true) {
        if (done()) return true;
        if (Clock::now() >= deadline) return false;
        const auto slice = std::min(deadline, Clock::now() + std::chrono::milliseconds(100));
        cv.wait_until(lock, slice);
        if (done()) return true;
        lock.unlock();
        const Background* dead = ctx.deadLaunch();
        lock.lock();
        if (dead) {
            *why = fmt::format("launch '{}' {} (log {}):\n{}", dead->name, describeStatus(dead->status), dead->log,
                               tail(dead->log, 8));
            return false;
        }
    }
}

double secondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string tail(const std::string& file, size_t lines)
{
    std::ifstream in(file);
    std::vector<std::string> all;
    for (std::string l; std::getline(in, l);) all.push_back(l);
    std::string out;
    for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += "      | " + all[i] + "\n";
    if (!out.empty()) out.pop_back();
    return out;
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log, const std::string& cwd,
            const std::vector<std::pair<std::string, std::string>>& env)
{
    std::cout.flush();
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        setpgid(0, 0);
        prctl(PR_SET_PDEATHSIG, SIGTERM);
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            ::close(fd);
        }
        const int null = ::open("/dev/null", O_RDONLY);
        if (null >= 0) dup2(null, 0);
        if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(126);
        for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, nullptr);
        std::vector<char*> argv;
        std::vector<std::string> copy = args;
        for (std::string& a : copy) argv.push_back(a.data());
        argv.push_back(nullptr);
        execvp(argv[0], argv.data());
        _exit(127);
    }
    setpgid(pid, pid);
    return pid;
}

std::string describeStatus(int status)
{
    if (WIFSIGNALED(status)) return fmt::format("killed by SIG{}", sigabbrev_np(WTERMSIG(status)));
    return fmt::format("exited with status {}", WEXITSTATUS(status));
}

}  // namespace smx::test
