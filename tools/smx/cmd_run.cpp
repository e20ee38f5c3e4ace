// smx run: validates a scenario, starts one `smx host` per process group, shows the components'
// states, restarts hosts per their restart policy, and stops everything in reverse order.
#include "common.h"
#include "control_client.h"
#include "host_processes.h"

#include <smx/client.h>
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
    bool keepRunning = false;            // --keep-running: the scenario's end_when_done is not applied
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
        if (!o.keepRunning)
            for (const std::string& c : s.endWhenDone)
                if (components_.count(c)) endWhen_.push_back(c);
    }

    int run();

  private:
    // Process groups on another host (`hosts:`): started and stopped by that host's `smx agent`.
    bool startRemote(Client& participant, const StatusWatcher& watcher);
    void stopRemote(Client& participant);
    void stopAll(Client& participant);
    void printStatus(const msg::ComponentStatus& st);
    // Starts the local process group `g`; under DDS Security only once every host already started
    // has matched it (joinSecure).
    void startLocal(const std::string& g);
    bool joinSecure(const std::string& g, const StatusWatcher& watcher);
    // Until every joined component's ports have matched (empty) or kJoinS passed (what is missing).
    std::string waitMatched(const StatusWatcher& watcher);
    // Under DDS Security: how long a new host may take to match, and how often it is started.
    static constexpr double kJoinS = 15.0;
    static constexpr int kStarts = 3;
    std::string unmatched(const StatusWatcher::Statuses& latest) const;
    static bool stopRequested();
    // `end_when_done:`: every one of them (those run here) says done, from the host that runs it now.
    bool allDone(const StatusWatcher::Statuses& latest);
    // The groups run, producers before their consumers (a group is next once no group left writes a
    // topic it reads), ties and cycles in file order: the order in which the flow is drained.
    std::vector<std::string> flowOrder() const;
    // Asks every host, in flowOrder, to finish what it was sent and have its writes acknowledged.
    void drainAll(Client& participant);
    std::vector<std::string> endWhen_;  // end_when_done's components among those run here
    // The groups in file order; under DDS Security, where they start one at a time, the sinks first
    // (groups whose outputs no other group reads, as the evaluator), so that they are there before
    // the flow they take in starts; then the others in file order, producers before the consumers
    // that start the flow (a pair that did not match is then found and restarted before much flows).
    std::vector<std::string> startOrder(bool secure) const
    {
        if (!secure) return groups_;
        std::map<std::string, std::set<std::string>> readers;  // topic -> groups reading it
        for (const ComponentConfig& c : scenario_.components)
            for (const auto& [port, topic] : c.inputs) readers[topic].insert(c.process);
        std::vector<std::string> sinks, rest;
        for (const std::string& g : groups_) {
            bool feedsOthers = false;
            for (const ComponentConfig* c : scenario_.componentsIn(g))
                for (const auto& [port, topic] : c->outputs)
                    for (const std::string& r : readers[topic]) feedsOthers = feedsOthers || r != g;
            (feedsOthers ? rest : sinks).push_back(g);
        }
        sinks.insert(sinks.end(), rest.begin(), rest.end());
        return sinks;
    }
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
    std::set<std::string> joined_;      // components of the groups started so far (local and remote)
    // Requests to the agents, on endpoints that stay (made at the first request).
    ControlClient& control(Client& participant)
    {
        if (!control_) control_ = std::make_unique<ControlClient>(participant);
        return *control_;
    }
    std::unique_ptr<ControlClient> control_;
    Clock::time_point start_ = Clock::now();
    bool allConnectedSaid_ = false;
};

bool Supervisor::startRemote(Client& participant, const StatusWatcher& watcher)
{
    std::error_code ec;
    const std::string file = std::filesystem::absolute(options_.file, ec).string();
    const std::string cwd = std::filesystem::current_path(ec).string();
    for (const std::string& g : startOrder(participant.secure())) {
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
        // Under DDS Security one at a time, as the local ones (joinSecure): asked again (the agent
        // stops the group's host first) when it has not matched within kJoinS, at most 3 starts.
        for (int start = 1;; ++start) {
            const std::optional<msg::ControlReply> reply = control(participant).request(c, 15.0);
            if (!reply) {
                say(fmt::format("host '{}' (process group '{}'): no `smx agent --name {}` answered on domain {} in 15 s",
                                host->second, g, host->second, domain_));
                return false;
            }
            if (!reply->ok()) {
                say(fmt::format("host '{}' refused process group '{}': {}", host->second, g, reply->message()));
                return false;
            }
            if (start == 1) remote_.push_back(g);
            say(fmt::format("host '{}': {}", host->second, reply->message()));
            if (!participant.secure()) break;
            for (const ComponentConfig* cc : scenario_.componentsIn(g)) joined_.insert(cc->name);
            const std::string missing = waitMatched(watcher);
            if (stopRequested()) return true;
            if (missing.empty()) {
                if (start > 1) say(fmt::format("host '{}': process group '{}' joined after {} starts", host->second, g, start));
                break;
            }
            if (start == kStarts) {
                say(fmt::format("host '{}' (process group '{}'): not matched after {} starts of {:.0f} s each under DDS "
                                "Security ({}); going on",
                                host->second, g, kStarts, kJoinS, missing));
                break;
            }
            say(fmt::format("host '{}' (process group '{}'): not matched in {:.0f} s under DDS Security ({}); starting "
                            "it again",
                            host->second, g, kJoinS, missing));
        }
    }
    return true;
}

void Supervisor::stopRemote(Client& participant)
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
        const std::optional<msg::ControlReply> reply = control(participant).request(c, kStopTimeoutS);
        say(reply ? fmt::format("host '{}': {}", host, reply->message())
                  : fmt::format("host '{}': no answer in {:.0f} s to stopping process group '{}' (the link is down?)",
                                host, kStopTimeoutS, *it));
    }
    remote_.clear();
}

void Supervisor::stopAll(Client& participant)
{
    const auto t0 = Clock::now();
    stopRemote(participant);
    local_.stopAll();
    say(fmt::format("stopped in {:.2f} s", std::chrono::duration<double>(Clock::now() - t0).count()));
}

bool Supervisor::allDone(const StatusWatcher::Statuses& latest)
{
    std::map<std::string, pid_t> pidOf;
    for (const auto& [group, pid] : local_.list()) pidOf[group] = pid;
    for (const std::string& name : endWhen_) {
        auto st = latest.find(name);
        if (st == latest.end() || st->second.scenario() != scenario_.name) return false;
        const ComponentConfig* c = scenario_.find(name);
        if (!scenario_.hostOf.count(c->process) && st->second.pid() != pidOf[c->process]) return false;
        bool done = false;
        for (const msg::KeyValue& kv : st->second.metrics()) done = done || (kv.key() == "done" && kv.value() == "true");
        if (!done) return false;
    }
    return true;
}

std::vector<std::string> Supervisor::flowOrder() const
{
    std::map<std::string, std::set<std::string>> writers;  // topic -> groups writing it
    for (const std::string& g : groups_)
        for (const ComponentConfig* c : scenario_.componentsIn(g))
            for (const auto& [port, topic] : c->outputs) writers[topic].insert(g);
    std::vector<std::string> left = groups_, order;
    while (!left.empty()) {
        auto fed = [&](const std::string& g) {  // a group still left writes one of g's inputs
            for (const ComponentConfig* c : scenario_.componentsIn(g))
                for (const auto& [port, topic] : c->inputs)
                    for (const std::string& w : writers[topic])
                        if (w != g && std::find(left.begin(), left.end(), w) != left.end()) return true;
            return false;
        };
        auto next = std::find_if(left.begin(), left.end(), [&](const std::string& g) { return !fed(g); });
        if (next == left.end()) next = left.begin();  // a cycle (the verifier's pushes): file order
        order.push_back(*next);
        left.erase(next);
    }
    return order;
}

void Supervisor::drainAll(Client& participant)
{
    const auto t0 = Clock::now();
    constexpr double kDrainS = 10.0;
    std::string problems;
    for (const std::string& g : flowOrder()) {
        msg::Control c;
        c.target("host/" + g);
        c.command("drain");
        msg::KeyValue kv;
        kv.key("timeout_s");
        kv.value(fmt::format("{}", kDrainS));
        c.args().push_back(kv);
        const std::optional<msg::ControlReply> reply = control(participant).request(c, kDrainS + 5);
        if (!reply)
            problems += fmt::format("; host '{}': no answer in {:.0f} s", g, kDrainS + 5);
        else if (!reply->ok())
            problems += fmt::format("; host '{}': {}", g, reply->message());
    }
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    say(problems.empty() ? fmt::format("the flow drained in {:.2f} s ({} hosts, producers first)", s, groups_.size())
                         : fmt::format("the flow did not drain fully in {:.2f} s{}", s, problems));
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

void Supervisor::startLocal(const std::string& g)
{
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

bool Supervisor::stopRequested()
{
    sigset_t pending;
    sigpending(&pending);
    return sigismember(&pending, SIGINT) == 1 || sigismember(&pending, SIGTERM) == 1;
}

// Every port of the components started so far against what the scenario wires to it among them:
// "relay.in (in, /examples/ticks): 0 of 1 writers; ...", empty when all have matched (a port may
// match more: tools, other scenarios). Only statuses of the hosts running now count.
std::string Supervisor::unmatched(const StatusWatcher::Statuses& latest) const
{
    std::map<std::string, pid_t> pidOf;
    for (const auto& [group, pid] : local_.list()) pidOf[group] = pid;
    std::map<std::string, int> writers, readers;  // topic -> ports among the joined components
    for (const ComponentConfig& c : scenario_.components) {
        if (!joined_.count(c.name)) continue;
        for (const auto& [port, topic] : c.outputs) ++writers[topic];
        for (const auto& [port, topic] : c.inputs) ++readers[topic];
    }
    std::string missing;
    for (const ComponentConfig& c : scenario_.components) {
        if (!joined_.count(c.name)) continue;
        auto st = latest.find(c.name);
        const bool remote = scenario_.hostOf.count(c.process) > 0;  // its pid is the agent's to know
        if (st == latest.end() || st->second.scenario() != scenario_.name || st->second.state() == "exited" ||
            (!remote && st->second.pid() != pidOf[c.process])) {
            missing += fmt::format("{}: no status yet; ", c.name);
            continue;
        }
        for (const msg::PortStatus& p : st->second.ports()) {
            const bool in = p.is_input();
            const int expected = in ? writers[p.topic()] : readers[p.topic()];
            if (int(p.matched()) < expected)
                missing += fmt::format("{}.{} ({}, {}): {} of {} {}; ", c.name, p.name(), in ? "in" : "out", p.topic(),
                                       p.matched(), expected, in ? "writers" : "readers");
        }
    }
    if (missing.size() >= 2) missing.resize(missing.size() - 2);
    return missing;
}

std::string Supervisor::waitMatched(const StatusWatcher& watcher)
{
    const auto t0 = Clock::now();
    std::string missing = unmatched(watcher.latest());
    while (!missing.empty() && std::chrono::duration<double>(Clock::now() - t0).count() < kJoinS && !stopRequested()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        local_.poll();
        missing = unmatched(watcher.latest());
    }
    return missing;
}

// Under DDS Security the hosts join one at a time: Fast DDS 2.9.1 can leave a pair of participants
// unauthenticated or unmatched when several authenticate at once (upstream eProsima/Fast-DDS #3362,
// #4188, #4220, #4268; config/security/README.md). A host is started once every host before it has
// matched everything the scenario wires between them; one that has not within 15 s is started again,
// at most 3 times. false when a stop was asked meanwhile.
bool Supervisor::joinSecure(const std::string& g, const StatusWatcher& watcher)
{
    for (const ComponentConfig* c : scenario_.componentsIn(g)) joined_.insert(c->name);
    for (int start = 1;; ++start) {
        startLocal(g);
        const std::string missing = waitMatched(watcher);
        if (stopRequested()) return false;
        if (missing.empty()) {
            if (start > 1) say(fmt::format("host '{}' joined after {} starts", g, start));
            return true;
        }
        if (start == kStarts) {
            say(fmt::format("host '{}': not matched after {} starts of {:.0f} s each under DDS Security ({}); going on",
                            g, kStarts, kJoinS, missing));
            return true;
        }
        say(fmt::format("host '{}': not matched in {:.0f} s under DDS Security ({}); starting it again", g, kJoinS,
                        missing));
        local_.stop(g);
    }
}

int Supervisor::run()
{
    Client participant(domain_);
    // The agents' control endpoints go before the participant they live on; made now, so that they
    // are matched by the time of the first request.
    struct DropControl
    {
        std::unique_ptr<ControlClient>& client;
        ~DropControl() { client.reset(); }
    } dropControl{control_};
    if (!scenario_.hostOf.empty() || !endWhen_.empty()) control(participant);
    StatusWatcher watcher(participant);
    watcher.onStatus([this](const msg::ComponentStatus& st) { printStatus(st); });
    // A host that dies cannot say so: smx run says "failed" for its components (their last status,
    // with what happened as the error), which monitors and dashboards show until the restart reports.
    // Not under DDS Security, where smx run's identity only reads the monitoring topics.
    std::unique_ptr<Writer<msg::ComponentStatus>> failures;
    if (!participant.secure())
        failures = std::make_unique<Writer<msg::ComponentStatus>>(participant, dds::kStatusTopic, dds::kStatusWriterProfile);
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
            failures->write(st);
        }
    });
    struct Forget
    {
        HostProcesses& hosts;
        std::unique_ptr<Writer<msg::ComponentStatus>>& writer;
        ~Forget()
        {
            hosts.onFailure(nullptr);
            writer.reset();
        }
    } forget{local_, failures};
    say(fmt::format("scenario '{}' ({}): {} components in {} processes, domain {}", scenario_.name, options_.file,
                    components_.size(), groups_.size(), domain_));
    if (!endWhen_.empty()) {
        std::string names;
        for (const std::string& c : endWhen_) names += (names.empty() ? "" : ", ") + c;
        say(fmt::format("ends by itself once {} {} done (end_when_done; --keep-running: only on Ctrl-C)", names,
                        endWhen_.size() > 1 ? "are" : "is"));
    } else if (!scenario_.endWhenDone.empty() && !options_.keepRunning) {
        say("end_when_done names no component run here (--processes): stop it with Ctrl-C");
    }
    for (const std::string& g : startOrder(participant.secure())) {
        if (scenario_.hostOf.count(g)) continue;
        if (!participant.secure()) {
            startLocal(g);
            continue;
        }
        if (!joinSecure(g, watcher)) break;  // stopped meanwhile (Ctrl-C): the loop below stops the rest
    }
    if (!stopRequested() && !startRemote(participant, watcher)) {
        stopAll(participant);
        return kFailure;
    }

    sigset_t stopSignals;
    sigemptyset(&stopSignals);
    sigaddset(&stopSignals, SIGINT);
    sigaddset(&stopSignals, SIGTERM);
    timespec tick{0, 20 * 1000 * 1000};
    for (unsigned ticks = 0;; ++ticks) {
        int sig = sigtimedwait(&stopSignals, nullptr, &tick);
        if (sig == SIGINT || sig == SIGTERM) {
            say(fmt::format("stopping ({})", sig == SIGINT ? "SIGINT" : "SIGTERM"));
            stopAll(participant);
            return kOk;
        }
        local_.poll();
        if (!endWhen_.empty() && ticks % 10 == 0 && allDone(watcher.latest())) {
            std::string names;
            for (const std::string& c : endWhen_) names += (names.empty() ? "" : ", ") + c;
            say(fmt::format("{} done after {:.2f} s: the flow drains, then the hosts stop", names,
                            std::chrono::duration<double>(Clock::now() - start_).count()));
            drainAll(participant);
            stopAll(participant);
            return kOk;
        }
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
    cmd->add_flag("--keep-running", options.keepRunning,
                  "run until Ctrl-C even when the scenario's end_when_done components are done");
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
