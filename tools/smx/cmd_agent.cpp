// smx agent: runs on each machine of a scenario spread over several (`hosts:`), and starts and stops
// `smx host` processes there when `smx run` asks over smx/control (target "agent/<name>"):
//   start  scenario, process, domain, restart, cwd, set (repeated), plugin (repeated)
//   stop   process
//   list   -> values: <process> = <pid>
// It restarts the hosts it runs per their restart policy, reports what it does on smx/monitor/log
// (and its terminal), and stops them all when it is stopped (Ctrl-C, SIGTERM).
#include "common.h"
#include "host_processes.h"

#include <smx/client.h>
#include <smx/control.h>
#include <smx/msg/types.h>

#include <fmt/format.h>


#include <csignal>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <unistd.h>

namespace smx::cli {
namespace {

std::string hostName()
{
    char buf[256] = {};
    gethostname(buf, sizeof(buf) - 1);
    std::string s = buf;
    for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
    return s;
}

ClientOptions agentOptions(const std::string& name)
{
    ClientOptions o;
    o.name = "smx agent " + name;
    return o;
}

class Agent
{
  public:
    Agent(std::string name, int domain)
        : name_(std::move(name)), domain_(domain), client_(domain, agentOptions(name_)),
          log_(client_, dds::kLogTopic, dds::kWriterProfile),
          control_(client_, "agent/" + name_, [this](const msg::Control& c, msg::ControlReply& reply) {
              if (c.target() != "agent/" + name_) return false;
              reply = handle(c);
              return true;
          })
    {
    }

    void say(const std::string& line, int level = 2)
    {
        std::lock_guard<std::mutex> lock(sayMutex_);
        std::cout << "smx agent " << name_ << ": " << line << std::endl;
        msg::LogRecord r;
        r.header().source("agent/" + name_);
        r.header().seq(++logSeq_);
        r.header().stamp_ns(msg::nowNs());
        r.component_name("agent/" + name_);
        r.process("agent/" + name_);
        r.level(level);
        r.message(line);
        log_.write(r);
    }

    int run()
    {
        say(fmt::format("ready on domain {} (smx run's `hosts: {{{}: [...]}}` starts process groups here)", domain_, name_));
        sigset_t stop;
        sigemptyset(&stop);
        sigaddset(&stop, SIGINT);
        sigaddset(&stop, SIGTERM);
        timespec tick{0, 20 * 1000 * 1000};
        while (true) {
            const int sig = sigtimedwait(&stop, nullptr, &tick);
            if (sig == SIGINT || sig == SIGTERM) break;
            hosts_.poll();
        }
        control_.stop();
        say("stopping its hosts");
        hosts_.stopAll();
        return kOk;
    }

  private:
    // On a DDS thread, once per request (ControlServer).
    msg::ControlReply handle(const msg::Control& c)
    {
        msg::ControlReply reply;
        reply.ok(false);
        std::map<std::string, std::vector<std::string>> args;
        for (const msg::KeyValue& kv : c.args()) args[kv.key()].push_back(kv.value());
        auto one = [&](const std::string& k) { return args.count(k) ? args[k].front() : std::string(); };
        if (c.command() == "list") {
            for (const auto& [group, pid] : hosts_.list()) {
                msg::KeyValue kv;
                kv.key(group);
                kv.value(std::to_string(pid));
                reply.values().push_back(kv);
            }
            reply.ok(true);
            reply.message(fmt::format("{} host(s)", reply.values().size()));
            return reply;
        }
        if (c.command() == "stop") {
            const std::string group = one("process");
            reply.ok(hosts_.stop(group));
            reply.message(reply.ok() ? "stopped process group '" + group + "'" : "no process group '" + group + "' here");
            return reply;
        }
        if (c.command() != "start") {
            reply.message("unknown command '" + c.command() + "' (an agent knows: start, stop, list)");
            return reply;
        }
        HostSpec h;
        h.scenario = one("scenario");
        h.group = one("process");
        h.cwd = one("cwd");
        h.overrides = args["set"];
        h.plugins = args["plugin"];
        h.domain = domain_;
        const std::string restart = one("restart");
        h.restart = restart == "always" ? RestartPolicy::Always
                    : restart == "on-failure" ? RestartPolicy::OnFailure
                                              : RestartPolicy::Never;
        if (h.scenario.empty() || h.group.empty()) {
            reply.message("start: give scenario and process");
            return reply;
        }
        if (one("domain") != std::to_string(domain_)) {
            reply.message(fmt::format("start: this agent is on domain {}, the request for domain {}", domain_, one("domain")));
            return reply;
        }
        // The scenario must be there, the same file: it is validated here as smx run validated it.
        auto s = loadScenarioOrReport(h.scenario, h.overrides);
        if (!s) {
            reply.message("start: " + h.scenario + " does not load here (see the agent's terminal)");
            return reply;
        }
        if (s->componentsIn(h.group).empty()) {
            reply.message("start: " + h.scenario + " has no process group '" + h.group + "'");
            return reply;
        }
        std::string names;
        for (const ComponentConfig* comp : s->componentsIn(h.group)) names += (names.empty() ? "" : ", ") + comp->name;
        const std::string group = h.group;
        hosts_.start(std::move(h), names);
        reply.ok(true);
        reply.message(fmt::format("started process group '{}' ({})", group, names));
        return reply;
    }

    std::string name_;
    int domain_;
    Client client_;
    Writer<msg::LogRecord> log_;
    std::mutex sayMutex_;
    uint64_t logSeq_ = 0;
    HostProcesses hosts_{[this](const std::string& line) { say(line); }};
    ControlServer control_;  // last: its requests use the above
};

}  // namespace

void addAgent(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("agent", "Start and stop this machine's hosts for `smx run` (scenario `hosts:`)");
    static std::string name;
    static std::optional<int> domain;
    cmd->add_option("--name", name, "the name `hosts:` gives this machine (default: the host name)");
    cmd->add_option("--domain", domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    static std::string discoveryServer, secure;
    addDiscoveryServerOption(cmd, discoveryServer);
    cmd->add_option("--secure", secure,
                    "DDS Security: prove the identity agent_<name> of DIR (config/security/smx-security.sh "
                    "<scenario with hosts:> DIR, the same DIR path as smx run's); the hosts it starts prove their "
                    "process groups'");
    cmd->callback([&status] {
        if (!applyDiscoveryServer("smx agent", discoveryServer)) {
            status = kBadInput;
            return;
        }
        loadPluginsOrWarn();
        if (name.empty()) name = hostName();
        if (!secure.empty()) {
            std::error_code ec;
            const std::string dir = std::filesystem::absolute(secure, ec).string();
            setenv("SMX_SECURITY", dir.c_str(), 1);
            setenv("SMX_IDENTITY", ("agent_" + name).c_str(), 1);
            try {
                (void)dds::securityProperties(dds::securityFromEnvironment());
            } catch (const std::exception& e) {
                std::cerr << "smx agent " << name << ": --secure: " << e.what()
                          << " (is '" << name << "' a machine of the scenario's hosts:?)\n";
                status = kBadInput;
                return;
            }
        }
        try {
            Agent agent(name, dds::resolveDomain(domain, std::nullopt));
            status = agent.run();
        } catch (const std::exception& e) {
            std::cerr << "smx agent " << name << ": error: " << e.what() << "\n";
            status = kFailure;
        }
    });
}

}  // namespace smx::cli
