// Steps that start and stop processes: launch, kill, record, stop, run.
#include "steps.h"


#include <fmt/format.h>

#include <algorithm>
#include <csignal>
#include <map>
#include <random>
#include <set>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace smx::test {
namespace {

std::string smxBinary()
{
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("smx") : (self.parent_path() / "smx").string();
}

std::string joined(const std::vector<std::string>& v, const char* sep = ", ")
{
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : sep) + x;
    return s;
}

// ---- launch --------------------------------------------------------------------------------------

// The components and process groups of a scenario file and its includes, read without the plugins
// (smx run validates the whole file).
void outline(const std::string& file, std::vector<std::pair<std::string, std::string>>& out, int depth = 0)
{
    if (depth > 16) return;
    YAML::Node root = YAML::LoadFile(file);
    const fs::path dir = fs::path(file).parent_path();
    if (const YAML::Node inc = root["include"]) {
        std::vector<std::string> files;
        if (inc.IsScalar()) files.push_back(inc.Scalar());
        if (inc.IsSequence())
            for (const YAML::Node& f : inc) files.push_back(f.Scalar());
        for (const std::string& f : files) outline(fs::path(f).is_absolute() ? f : (dir / f).string(), out, depth + 1);
    }
    for (const YAML::Node& c : root["components"]) {
        if (!c["name"]) continue;
        const std::string name = c["name"].as<std::string>();
        out.emplace_back(name, c["process"] ? c["process"].as<std::string>() : name);
    }
}

std::string launchName(const Opts& o)
{
    return o.str("name", fs::path(o.str("scenario")).stem().string());
}

void checkLaunch(const Opts& o, Vars& vars)
{
    const std::string file = o.resolvePath(o.requiredStr("scenario"));
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) o.fail("scenario", "no such file: " + file);
    std::vector<std::pair<std::string, std::string>> comps;
    try {
        outline(file, comps);
    } catch (const YAML::Exception& e) {
        o.fail("scenario", fmt::format("{}: {}", file, e.what()));
    }
    std::vector<std::string> groups;
    for (const auto& [c, g] : comps) {
        if (std::find(groups.begin(), groups.end(), g) == groups.end()) groups.push_back(g);
    }
    const std::vector<std::string> procs = o.strings("processes");
    for (size_t i = 0; i < procs.size(); ++i) {
        if (std::find(groups.begin(), groups.end(), procs[i]) == groups.end()) {
            const YAML::Node n = o.get("processes");
            o.failAt(n.IsSequence() ? n[i] : n, o.key("processes"),
                     fmt::format("'{}' is not a process group of {} (groups: {})", procs[i], file, joined(groups)));
        }
    }
    for (const std::string& s : o.strings("set")) {
        if (s.find('.') == std::string::npos || s.find('=') == std::string::npos) {
            o.fail("set", fmt::format("'{}': expected <component>.<property>=<value>", s));
        }
    }
    o.str("cwd");
    o.flag("ends_by_itself", false);
    if (o.has("env")) {
        if (!o.get("env").IsMap()) o.fail("env", "expected a map of variable: value");
        for (const auto& kv : o.get("env")) {
            if (!kv.second.IsScalar()) o.failAt(kv.second, o.key("env." + kv.first.Scalar()), "expected a scalar value");
        }
    }
    const std::string name = launchName(o);
    if (vars.named.count(name)) o.fail("name", fmt::format("'{}' is already the name of a {} step", name, vars.named[name]));
    vars.named[name] = "launch";
}

std::string labelLaunch(const Opts& o)
{
    std::string s = "launch " + launchName(o);
    const auto p = o.strings("processes");
    if (!p.empty()) s += " (processes " + joined(p) + ")";
    return s;
}

Outcome runLaunch(Context& ctx, const Opts& o, Clock::time_point)
{
    const std::string file = o.path("scenario");
    const std::string name = launchName(o);
    std::vector<std::string> args = {smxBinary(), "run", file, "--domain", std::to_string(ctx.domain)};
    for (const std::string& s : o.strings("set")) args.insert(args.end(), {"--set", s});
    const auto procs = o.strings("processes");
    if (!procs.empty()) args.insert(args.end(), {"--processes", joined(procs, ",")});
    // The script decides when a launch ends: the scenario's end_when_done only with ends_by_itself.
    const bool endsByItself = o.flag("ends_by_itself", false);
    if (!endsByItself) args.push_back("--keep-running");
    Background b;
    b.name = name;
    b.what = "launch";
    b.endsByItself = endsByItself;
    b.log = ctx.vars.fixed.at("tmp") + "/" + name + ".log";
    std::vector<std::pair<std::string, std::string>> comps;
    outline(file, comps);
    for (const auto& [c, g] : comps) {
        if (procs.empty() || std::find(procs.begin(), procs.end(), g) != procs.end()) b.components.push_back(c);
    }
    std::vector<std::pair<std::string, std::string>> env;
    if (o.has("env")) {
        for (const auto& kv : o.get("env")) {
            env.emplace_back(kv.first.Scalar(), o.expand(kv.second.Scalar(), kv.second, o.key("env." + kv.first.Scalar())));
        }
    }
    b.pid = spawn(args, b.log, o.str("cwd"), env);
    ctx.background.push_back(b);
    return {true, fmt::format("smx run pid {}: {}; log {}", b.pid, joined(b.components), b.log), ""};
}

// ---- kill ----------------------------------------------------------------------------------------

int signalNumber(const std::string& s)
{
    for (int sig = 1; sig < NSIG; ++sig) {
        const char* a = sigabbrev_np(sig);
        if (a && (s == a || s == std::string("SIG") + a)) return sig;
    }
    return 0;
}

void checkKill(const Opts& o, Vars&)
{
    if (o.has("process") == o.has("component")) o.fail("process", "give one of `process:` and `component:`");
    o.str("process");
    o.str("component");
    if (!signalNumber(o.str("signal", "KILL"))) o.fail("signal", "unknown signal (KILL, TERM, INT, ...)");
}

std::string labelKill(const Opts& o)
{
    return fmt::format("kill {} {} with SIG{}", o.has("process") ? "process" : "component",
                       o.has("process") ? o.str("process") : o.str("component"), o.str("signal", "KILL"));
}

Outcome runKill(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    const std::string process = o.str("process"), component = o.str("component");
    int32_t pid = 0;
    std::string host;
    auto find = [&](const StatusWatcher::Statuses& all) {
        for (const auto& [name, st] : all) {
            if ((!component.empty() && name == component) || (!process.empty() && st.process() == process)) {
                if (st.pid() <= 0 || st.state() == "exited") continue;
                pid = st.pid();
                host = st.process();
                return true;
            }
        }
        return false;
    };
    while (!ctx.status.waitFor(find, std::chrono::milliseconds(100))) {
        if (Clock::now() >= deadline) return {false, "", "no status with a pid for it on smx/monitor/status"};
    }
    const int sig = signalNumber(o.str("signal", "KILL"));
    if (::kill(pid, sig) != 0) return {false, "", fmt::format("kill({}, {}): {}", pid, sig, std::strerror(errno))};
    if (o.has("as")) ctx.vars.results[o.str("as")] = {{"pid", std::to_string(pid)}, {"process", host}};
    return {true, fmt::format("host '{}' pid {}", host, pid), ""};
}

// ---- chaos --------------------------------------------------------------------------------------

void checkChaos(const Opts& o, Vars&)
{
    if (o.strings("processes").empty()) o.fail("processes", "expected the process groups to kill from: [a, b, ...]");
    const double every = o.num("every", 3), length = o.num("for", 60);
    if (every <= 0) o.fail("every", "must be positive (s between kills)");
    if (length <= 0) o.fail("for", "must be positive (s of chaos)");
    if (o.num("timeout", 10) <= length) o.fail("timeout", fmt::format("must exceed `for` ({:g} s)", length));
    if (!signalNumber(o.str("signal", "KILL"))) o.fail("signal", "unknown signal (KILL, TERM, INT, ...)");
    o.num("seed", 1);
}

std::string labelChaos(const Opts& o)
{
    return fmt::format("chaos: SIG{} to one of {} every {:g} s for {:g} s", o.str("signal", "KILL"),
                       joined(o.strings("processes")), o.num("every", 3), o.num("for", 60));
}

// Every `every` s (0.5 to 1.5 times, at random) a random one of the process groups gets the signal:
// its host's pid from the latest ComponentStatus, once that is a pid not hit before (a restarted
// host); a group still restarting is passed over for that tick.
Outcome runChaos(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    const std::vector<std::string> groups = o.strings("processes");
    const double every = o.num("every", 3);
    const int sig = signalNumber(o.str("signal", "KILL"));
    std::mt19937 rng(uint32_t(o.num("seed", 1)));
    std::uniform_real_distribution<double> jitter(0.5, 1.5);
    std::uniform_int_distribution<size_t> pick(0, groups.size() - 1);
    const auto end = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                           std::chrono::duration<double>(o.num("for", 60))));
    std::set<int32_t> hit;
    std::map<std::string, int> kills;
    int skipped = 0;
    std::string order;
    auto next = Clock::now();
    while (true) {
        next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(every * jitter(rng)));
        if (next >= end) break;
        std::this_thread::sleep_until(next);
        const std::string group = groups[pick(rng)];
        int32_t pid = 0;
        ctx.status.waitFor(
            [&](const StatusWatcher::Statuses& all) {
                for (const auto& [name, st] : all) {
                    if (st.process() == group && st.pid() > 0 && st.state() != "exited" && !hit.count(st.pid())) {
                        pid = st.pid();
                        return true;
                    }
                }
                return false;
            },
            std::chrono::milliseconds(0));
        if (pid == 0 || ::kill(pid, sig) != 0) {
            ++skipped;  // not back yet from the last kill
            continue;
        }
        hit.insert(pid);
        ++kills[group];
        order += (order.empty() ? "" : " ") + group;
    }
    std::this_thread::sleep_until(end);
    int total = 0;
    std::string per;
    for (const auto& [g, n] : kills) {
        total += n;
        per += fmt::format("{}{} {}", per.empty() ? "" : ", ", g, n);
    }
    if (o.has("as")) ctx.vars.results[o.str("as")] = {{"kills", std::to_string(total)}, {"skipped", std::to_string(skipped)}};
    if (total == 0) return {false, "", "no host was found to kill"};
    return {true, fmt::format("{} kills ({}), {} ticks passed over (a host restarting); order: {}", total, per, skipped, order), ""};
}

// ---- record --------------------------------------------------------------------------------------

void checkRecord(const Opts& o, Vars& vars)
{
    o.requiredStr("output");
    if (o.strings("topics").empty() && !o.flag("all", false)) o.fail("topics", "give `topics:` or `all: true`");
    const std::string name = o.str("name", "record");
    if (vars.named.count(name)) o.fail("name", fmt::format("'{}' is already the name of a {} step", name, vars.named[name]));
    vars.named[name] = "record";
}

std::string labelRecord(const Opts& o)
{
    return fmt::format("record {} to {}", o.flag("all", false) ? "all topics" : joined(o.strings("topics")),
                       fs::path(o.str("output")).filename().string());
}

Outcome runRecord(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    const std::string name = o.str("name", "record");
    const auto topics = o.strings("topics");
    std::vector<std::string> args = {smxBinary(), "record"};
    args.insert(args.end(), topics.begin(), topics.end());
    if (o.flag("all", false)) args.push_back("--all");
    args.insert(args.end(), {"-o", o.path("output"), "--domain", std::to_string(ctx.domain)});
    // Ready when it reads every topic that has a writer now: a reader that was not there before.
    std::map<std::string, std::set<std::string>> before;
    for (const std::string& t : topics) before[t] = ctx.graph.topic(t).readers;
    Background b;
    b.name = name;
    b.what = "record";
    b.log = ctx.vars.fixed.at("tmp") + "/" + name + ".log";
    b.pid = spawn(args, b.log, "");
    ctx.background.push_back(b);
    for (const std::string& t : topics) {
        if (ctx.graph.topic(t).writers.empty()) continue;
        const bool ready = ctx.graph.waitFor(
            t,
            [&](const TopicInfo& g) {
                for (const std::string& r : g.readers) {
                    if (!before[t].count(r)) return true;
                }
                return false;
            },
            deadline);
        if (!ready) return {false, "", fmt::format("smx record did not subscribe to {} (log {})", t, b.log)};
    }
    return {true, fmt::format("smx record pid {}; log {}", b.pid, b.log), ""};
}

// ---- stop ----------------------------------------------------------------------------------------

void checkStop(const Opts& o, Vars& vars)
{
    const std::string name = o.requiredStr("name");
    if (!vars.named.count(name) || vars.named[name] == "watch") {
        o.fail("name", fmt::format("no earlier launch or record step is named '{}'", name));
    }
    o.optNum("expect_exit");
}

std::string labelStop(const Opts& o) { return "stop " + o.str("name"); }

Outcome runStop(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    Background* b = ctx.findBackground(o.str("name"));
    if (!b) return {false, "", "not started"};
    const bool wasExited = b->exited;
    ctx.stop(*b, std::max(0.1, std::chrono::duration<double>(deadline - Clock::now()).count()));
    const std::string how = describeStatus(b->status) + (wasExited ? " (before the stop)" : "");
    if (o.has("expect_exit")) {
        const int want = int(o.num("expect_exit", 0));
        if (!WIFEXITED(b->status) || WEXITSTATUS(b->status) != want) {
            return {false, how, fmt::format("expected exit status {} (log {})", want, b->log)};
        }
    }
    return {true, how, ""};
}

// ---- run -----------------------------------------------------------------------------------------

void checkRun(const Opts& o, Vars&)
{
    if (o.strings("command").empty()) o.fail("command", "expected the command as a list: [program, args...]");
    o.optNum("expect_exit");
    o.tree("stdout");
    o.str("cwd");
}

std::string labelRun(const Opts& o)
{
    auto c = o.strings("command");
    std::string s = "run";
    for (size_t i = 0; i < c.size() && i < 4; ++i) s += " " + (i == 0 ? fs::path(c[i]).filename().string() : c[i]);
    return s + (c.size() > 4 ? " ..." : "");
}

// The exit status and output of a finished command against the step's expect_exit (default 0) and stdout.
Outcome checkExit(Context& ctx, const Opts& o, int status, const std::string& log)
{
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    const std::string out = text.str();
    if (o.has("as")) ctx.vars.results[o.str("as")] = {{"stdout", out}, {"exit", std::to_string(WEXITSTATUS(status))}};
    const std::string how = describeStatus(status);
    const int want = int(o.num("expect_exit", 0));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != want) {
        return {false, how, fmt::format("expected exit status {}; output:\n{}", want, tail(log, 10))};
    }
    if (o.has("stdout")) {
        std::string why;
        if (!msgyaml::matches(YAML::Node(out), o.tree("stdout"), "stdout", &why)) {
            return {false, how, why + "; output:\n" + tail(log, 10)};
        }
    }
    // The command's last line (what it measured) goes into the step's line.
    std::string last, line;
    for (std::istringstream lines(out); std::getline(lines, line);)
        if (!line.empty()) last = line;
    return {true, last.empty() ? how : how + ": " + last, ""};
}

Outcome runRun(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    auto args = o.strings("command");
    if (args[0] == "smx") args[0] = smxBinary();
    static int runs = 0;
    const std::string log = fmt::format("{}/run-{}.log", ctx.vars.fixed.at("tmp"), ++runs);
    const pid_t pid = spawn(args, log, o.str("cwd"));
    int status = 0;
    bool done = false;
    while (Clock::now() < deadline) {
        if (waitpid(pid, &status, WNOHANG) == pid) {
            done = true;
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!done) {
        ::kill(-pid, SIGKILL);
        waitpid(pid, &status, 0);
        return {false, "", fmt::format("still running at the timeout; killed (log {})", log)};
    }
    return checkExit(ctx, o, status, log);
}

// ---- spawn, join ---------------------------------------------------------------------------------

void checkSpawn(const Opts& o, Vars& vars)
{
    if (o.strings("command").empty()) o.fail("command", "expected the command as a list: [program, args...]");
    o.str("cwd");
    const std::string name = o.requiredStr("name");
    if (vars.named.count(name)) o.fail("name", fmt::format("'{}' is already the name of a {} step", name, vars.named[name]));
    vars.named[name] = "spawn";
}

std::string labelSpawn(const Opts& o) { return "spawn " + o.str("name") + ": " + labelRun(o).substr(4); }

Outcome runSpawn(Context& ctx, const Opts& o, Clock::time_point)
{
    auto args = o.strings("command");
    if (args[0] == "smx") args[0] = smxBinary();
    Background b;
    b.name = o.str("name");
    b.what = "spawn";
    b.log = ctx.vars.fixed.at("tmp") + "/" + b.name + ".log";
    b.pid = spawn(args, b.log, o.str("cwd"));
    ctx.background.push_back(b);
    if (o.has("as")) ctx.vars.results[o.str("as")] = {{"pid", std::to_string(b.pid)}};
    return {true, fmt::format("pid {}; log {}", b.pid, b.log), ""};
}

void checkJoin(const Opts& o, Vars& vars)
{
    const std::string name = o.requiredStr("name");
    if (!vars.named.count(name) || vars.named[name] != "spawn")
        o.fail("name", fmt::format("no earlier spawn step is named '{}'", name));
    o.optNum("expect_exit");
    o.tree("stdout");
}

std::string labelJoin(const Opts& o) { return "join " + o.str("name"); }

// Waits for a spawned command to end by itself (killed at the timeout), then checks it as `run` does.
Outcome runJoin(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    Background* b = ctx.findBackground(o.str("name"));
    if (!b) return {false, "", "not started"};
    while (!b->exited && Clock::now() < deadline) {
        if (waitpid(b->pid, &b->status, WNOHANG) == b->pid) b->exited = true;
        else std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (!b->exited) {
        ctx.stop(*b, 1.0);
        return {false, "", fmt::format("still running at the timeout; stopped (log {}):\n{}", b->log, tail(b->log, 10))};
    }
    b->stopped = true;
    return checkExit(ctx, o, b->status, b->log);
}

}  // namespace

std::vector<StepKind> processSteps()
{
    return {
        {"launch", {"scenario", "set", "processes", "name", "cwd", "env", "ends_by_itself"}, 10, checkLaunch, labelLaunch,
         runLaunch},
        {"kill", {"process", "component", "signal"}, 10, checkKill, labelKill, runKill},
        {"chaos", {"processes", "every", "for", "signal", "seed"}, 10, checkChaos, labelChaos, runChaos},
        {"record", {"output", "topics", "all", "name"}, 10, checkRecord, labelRecord, runRecord},
        {"stop", {"name", "expect_exit"}, 10, checkStop, labelStop, runStop},
        {"run", {"command", "expect_exit", "stdout", "cwd"}, 30, checkRun, labelRun, runRun},
        {"spawn", {"command", "name", "cwd"}, 10, checkSpawn, labelSpawn, runSpawn},
        {"join", {"name", "expect_exit", "stdout"}, 60, checkJoin, labelJoin, runJoin},
    };
}

}  // namespace smx::test
