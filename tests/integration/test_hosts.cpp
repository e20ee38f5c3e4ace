// Several hosts (issue 9, issue 26): two network namespaces, an `smx agent` in each, the main
// scenario split across them (`hosts:` in tests/integration/scenarios/main_two_hosts.yaml) and run
// end to end under load on a bad link: both cores taken by smx_cpu_hog, the namespaces joined by
// smx_badlink (5 ms each way, 1 % of packets lost; tools/load/). The verification gives the result
// of the one-host run of the same scene and seed (every push's coverage and false positives within
// 0.02); when the link is cut, a monitor on one side shows the far components disconnected, and when
// it returns they are connected again, with the same pids (nothing restarted). Needs root (ip netns,
// /dev/net/tun): reported as skipped (exit 77 of the test's ctest) where namespaces cannot be made.
// SMX_IT_SMX names another smx binary (with its plugins beside it) for tools/crosshost_loop.sh --smx.
#include "process.h"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;
using smx::testing::Child;

namespace {

int sh(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

std::string smxBin()
{
    const char* e = std::getenv("SMX_IT_SMX");
    return e && *e ? e : SMX_BIN;
}

// The namespaces and the bad link between them (smx_badlink, a TUN device in each), removed again at
// the end whatever happens (the devices go with the link program).
struct Netns
{
    std::string a, b, da, db;
    bool ok = false;
    std::optional<Child> link;
    Netns(const std::string& dir, double delayMs, double lossPercent)
    {
        const std::string id = std::to_string(::getpid() % 100000);
        a = "smxA" + id, b = "smxB" + id, da = "sta" + id, db = "stb" + id;
        if (sh("ip netns add " + a) != 0 || sh("ip netns add " + b) != 0) return;
        std::ostringstream d, l;
        d << delayMs;
        l << lossPercent;
        link.emplace(std::vector<std::string>{SMX_BADLINK_BIN, "--a", a + ":" + da + ":10.211.0.1/24", "--b",
                                              b + ":" + db + ":10.211.0.2/24", "--delay-ms", d.str(), "--loss-percent",
                                              l.str(), "--report-s", "5"},
                     dir + "/badlink.log");
        ok = smx::testing::logShows(*link, "smx_badlink: ready", 10s);
    }
    // The link up, with the multicast route that DDS discovery needs (link down removes it).
    bool up()
    {
        return sh("ip -n " + a + " link set " + da + " up") == 0 &&
               sh("ip -n " + a + " route replace 224.0.0.0/4 dev " + da) == 0;
    }
    bool cut() { return sh("ip -n " + a + " link set " + da + " down") == 0; }
    std::string stop()
    {
        if (!link) return "";
        link->signal(SIGINT);
        link->wait(5s);
        return link->log();
    }
    ~Netns()
    {
        stop();
        sh("ip netns del " + a);
        sh("ip netns del " + b);
    }
};

// smx's QoS with UDP only: the namespaces share /dev/shm, where the shared-memory transport would
// carry the data past the cut link. Leases of 4 s, so that a cut shows within seconds.
std::string udpOnlyQos(const std::string& dir)
{
    std::ifstream in(SMX_SOURCE_DIR "/config/dds/smx_qos.xml");
    std::stringstream ss;
    ss << in.rdbuf();
    std::string x = ss.str();
    auto replaceAll = [&](const std::string& from, const std::string& to) {
        for (size_t p = x.find(from); p != std::string::npos; p = x.find(from, p + to.size())) x.replace(p, from.size(), to);
    };
    replaceAll("<transport_id>smx_shm</transport_id>\n          <transport_id>smx_udp</transport_id>",
               "<transport_id>smx_udp</transport_id>");
    replaceAll("<kind>AUTOMATIC</kind>", "<kind>OFF</kind>");
    replaceAll("            <leaseAnnouncement>",
               "            <leaseDuration><sec>4</sec><nanosec>0</nanosec></leaseDuration>\n            <leaseAnnouncement>");
    const std::string file = dir + "/smx_qos_udp.xml";
    std::ofstream(file) << x;
    return file;
}

// The latest line of a running `smx monitor --json` (one JSON array a second), by component name.
std::map<std::string, nlohmann::json> latest(const Child& monitor)
{
    std::istringstream in(monitor.log());
    std::string line, last;
    while (std::getline(in, line))
        if (!line.empty() && line[0] == '[') last = line;
    std::map<std::string, nlohmann::json> out;
    const nlohmann::json j = nlohmann::json::parse(last, nullptr, false);
    if (!j.is_array()) return out;
    for (const auto& c : j) out[c["name"].get<std::string>()] = c;
    return out;
}

bool waitUntil(const std::function<bool()>& f, std::chrono::seconds timeout)
{
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
        if (f()) return true;
        std::this_thread::sleep_for(250ms);
    }
    return f();
}

// Every push an evaluator scored (report.json): (object, pushes) -> (coverage, false positives).
using Scores = std::map<std::pair<int, int>, std::pair<double, double>>;
Scores scores(const std::string& report)
{
    std::ifstream in(report);
    const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    Scores out;
    if (!j.is_object() || !j.contains("pushes")) return out;
    for (const auto& p : j["pushes"])
        out[{p["object_id"].get<int>(), p["pushes"].get<int>()}] = {p["coverage"].get<double>(),
                                                                    p["false_positive_ratio"].get<double>()};
    return out;
}

std::string describe(const Scores& s)
{
    std::ostringstream o;
    o.precision(3);
    o << std::fixed;
    for (const auto& [key, v] : s)
        o << " object " << key.first << " push " << key.second << ": coverage " << v.first << ", fp " << v.second << ";";
    return o.str();
}

// Until the verifier is done and the evaluator has scored its last push (the verified object of the
// last push crosses the link after the verifier says done).
bool finished(const Child& monitor, const std::string& report, std::chrono::seconds timeout,
              std::map<std::string, nlohmann::json>& st)
{
    return waitUntil(
        [&] {
            st = latest(monitor);
            if (st.size() != 4 || !st.count("verifier") || st["verifier"]["metrics"].value("done", "") != "true")
                return false;
            const int pushes = std::atoi(st["verifier"]["metrics"].value("pushes", "0").c_str());
            int scored = 0;
            for (const auto& [key, v] : scores(report)) scored = std::max(scored, key.second);
            return pushes > 0 && scored == pushes;
        },
        timeout);
}

}  // namespace

// (Catch2's console reporter indents a test name's wrapped lines to its first ": " and aborts when
// that lies past its 80 columns: the ": " stays early.)
TEST_CASE("main scenario on two hosts, loaded and lossy: the one-host result, a cut link shown, rejoined unrestarted")
{
    if (::geteuid() != 0 || !std::filesystem::exists("/usr/sbin/ip") || !std::filesystem::exists("/dev/net/tun"))
        FAIL("network namespaces and TUN devices need root, iproute2 (tools/setup.sh installs it) and /dev/net/tun");
    const std::string dir = "/tmp/smx_it_hosts_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    std::cout << "logs in " << dir << "\n";
    const std::string scenario = SMX_SOURCE_DIR "/tests/integration/scenarios/main_two_hosts.yaml";

    // The one-host run of the same scene and seed, on a quiet machine: what the two hosts must give.
    Scores reference;
    {
        const std::string domain = std::to_string(smx::testing::testDomain("hosts_one_host"));
        Child monitor({smxBin(), "monitor", "--json", "--domain", domain}, dir + "/monitor_one.log");
        Child run({"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR, smxBin(), "run", "scenarios/lccp_push_verification.yaml",
                   "--domain", domain, "--set", "evaluator.output_dir=" + dir + "/one_host"},
                  dir + "/run_one.log");
        std::map<std::string, nlohmann::json> st;
        const bool done = finished(monitor, dir + "/one_host/report.json", 60s, st);
        INFO(run.log());
        REQUIRE(done);
        reference = scores(dir + "/one_host/report.json");
        run.signal(SIGINT);
        CHECK(run.wait(30s));
        monitor.signal(SIGINT);
    }
    std::cout << "one host:" << describe(reference) << "\n";

    // Both cores busy, and a link with delay and loss between the namespaces.
    Child hog({SMX_CPU_HOG_BIN}, dir + "/hog.log");
    REQUIRE(smx::testing::logShows(hog, "threads busy", 10s));
    Netns ns(dir, 5, 1);
    INFO("smx_badlink: " << (ns.link ? ns.link->log() : "not started"));
    REQUIRE(ns.ok);
    const std::string qos = udpOnlyQos(dir);
    const std::string domain = std::to_string(smx::testing::testDomain("hosts_netns"));
    auto in = [&](const std::string& netns, std::vector<std::string> args) {
        std::vector<std::string> all = {"/usr/sbin/ip", "netns", "exec", netns, "/usr/bin/env", "SMX_QOS_FILE=" + qos};
        all.insert(all.end(), args.begin(), args.end());
        return all;
    };
    Child agentA(in(ns.a, {smxBin(), "agent", "--name", "a", "--domain", domain}), dir + "/agent_a.log");
    Child agentB(in(ns.b, {smxBin(), "agent", "--name", "b", "--domain", domain}), dir + "/agent_b.log");
    Child monitor(in(ns.a, {smxBin(), "monitor", "--json", "--domain", domain}), dir + "/monitor.log");
    REQUIRE(waitUntil([&] { return agentA.log().find("ready") != std::string::npos &&
                                   agentB.log().find("ready") != std::string::npos; },
                      20s));
    const std::string out = dir + "/eval_out";
    // smx run in namespace a; the simulator and segmenter run there, the verifier and evaluator in b.
    std::vector<std::string> runArgs = in(ns.a, {smxBin(), "run", scenario, "--domain", domain, "--set",
                                                 "evaluator.output_dir=" + out});
    runArgs.insert(runArgs.begin() + 4, {"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR});
    Child run(runArgs, dir + "/run.log");

    // End to end across the link: the pushes from b answered by the simulator in a, scored in b.
    std::map<std::string, nlohmann::json> st;
    const bool done = finished(monitor, out + "/report.json", 120s, st);
    INFO(run.log() << "\n--- agent a\n" << agentA.log() << "\n--- agent b\n" << agentB.log());
    REQUIRE(done);
    const Scores two = scores(out + "/report.json");
    std::cout << "two hosts, loaded, 5 ms and 1 % loss:" << describe(two) << "\n";
    CHECK(two.size() == reference.size());
    for (const auto& [key, ref] : reference) {
        INFO("object " << key.first << " after " << key.second << " pushes: one host " << describe({{key, ref}})
                       << " two hosts " << (two.count(key) ? describe({{key, two.at(key)}}) : " not scored"));
        REQUIRE(two.count(key));
        CHECK(std::abs(two.at(key).first - ref.first) <= 0.02);
        CHECK(std::abs(two.at(key).second - ref.second) <= 0.02);
    }
    CHECK(st["simulator"]["hostname"] == st["verifier"]["hostname"]);  // one machine, two namespaces
    std::map<std::string, int> pids;
    for (const auto& [name, c] : st) {
        CHECK(c["shown_state"] == "connected");
        pids[name] = c["pid"].get<int>();
    }
    CHECK(run.log().find("host 'b': started process group 'verifier'") != std::string::npos);
    CHECK(agentB.log().find("started host 'evaluator'") != std::string::npos);

    // The link cut: the far side (b's components) shows disconnected in a's monitor, a's side connected.
    REQUIRE(ns.cut());
    const bool shownCut = waitUntil(
        [&] {
            st = latest(monitor);
            return st["verifier"]["shown_state"] == "disconnected" && st["evaluator"]["shown_state"] == "disconnected" &&
                   st["simulator"]["shown_state"] == "connected" && st["segmenter"]["shown_state"] == "connected";
        },
        30s);
    INFO(monitor.log().substr(monitor.log().size() > 3000 ? monitor.log().size() - 3000 : 0));
    CHECK(shownCut);
    // The cut outlasts both sides' leases (4 s) before the link returns. A cut that ends while one
    // side has dropped the other and the other not yet can leave endpoints matched on one side only
    // with Fast DDS 2.9.1 (seen here: the evaluator's ground_truth input unmatched for good while
    // the simulator's writer still counted it, 1 run in 3 with 1 % loss under load; upstream
    // eProsima/Fast-DDS #155, #457, #2838).
    std::this_thread::sleep_for(6s);

    // The link back: everything connected again, the same processes (no restart).
    REQUIRE(ns.up());
    const bool back = waitUntil(
        [&] {
            st = latest(monitor);
            if (st.size() != 4) return false;
            for (const auto& [name, c] : st)
                if (c["shown_state"] != "connected" || c["pid"].get<int>() != pids[name]) return false;
            return true;
        },
        40s);
    CHECK(back);

    run.signal(SIGINT);
    CHECK(run.wait(30s));
    INFO("--- smx run after the stop\n" << run.log() << "\n--- agent b\n" << agentB.log());
    CHECK(run.log().find("host 'b': stopped process group 'verifier'") != std::string::npos);
    monitor.signal(SIGINT);
    agentA.signal(SIGINT);
    agentB.signal(SIGINT);
    CHECK(agentA.wait(10s));
    CHECK(agentB.wait(10s));
    hog.signal(SIGINT);
    std::cout << ns.stop() << "\n";
    // Kept for a look at the logs when the link checks failed, or always with SMX_IT_KEEP set
    // (tools/crosshost_loop.sh keeps those of failed runs).
    const char* keep = std::getenv("SMX_IT_KEEP");
    if (shownCut && back && !(keep && *keep)) std::filesystem::remove_all(dir);
    else std::cout << "logs kept in " << dir << "\n";
}
