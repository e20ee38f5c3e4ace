// Several hosts (issue 9): two network namespaces joined by a veth pair, an `smx agent` in each, the
// main scenario split across them (`hosts:` in tests/integration/scenarios/main_two_hosts.yaml) and
// run end to end; when the link is cut, a monitor on one side shows the far components
// disconnected, and when it returns they are connected again, with the same pids (nothing
// restarted). Needs root (ip netns); skipped with a message where namespaces cannot be made.
#include "process.h"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;
using smx::testing::Child;

namespace {

int sh(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()); }

// The namespaces and the link, removed again at the end whatever happens.
struct Netns
{
    std::string a, b, va, vb;
    bool ok = false;
    Netns()
    {
        const std::string id = std::to_string(::getpid() % 100000);
        a = "smxA" + id, b = "smxB" + id, va = "sva" + id, vb = "svb" + id;
        ok = sh("ip netns add " + a) == 0 && sh("ip netns add " + b) == 0 &&
             sh("ip link add " + va + " type veth peer name " + vb) == 0 && sh("ip link set " + va + " netns " + a) == 0 &&
             sh("ip link set " + vb + " netns " + b) == 0 && sh("ip -n " + a + " addr add 10.211.0.1/24 dev " + va) == 0 &&
             sh("ip -n " + b + " addr add 10.211.0.2/24 dev " + vb) == 0 && sh("ip -n " + a + " link set lo up") == 0 &&
             sh("ip -n " + b + " link set lo up") == 0 && up();
    }
    // The link up, with the multicast route that DDS discovery needs (link down removes it).
    bool up()
    {
        return sh("ip -n " + a + " link set " + va + " up") == 0 && sh("ip -n " + b + " link set " + vb + " up") == 0 &&
               sh("ip -n " + a + " route replace 224.0.0.0/4 dev " + va) == 0 &&
               sh("ip -n " + b + " route replace 224.0.0.0/4 dev " + vb) == 0;
    }
    bool cut() { return sh("ip -n " + a + " link set " + va + " down") == 0; }
    ~Netns()
    {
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

}  // namespace

TEST_CASE("the main scenario split over two network namespaces: end to end, a cut link shown, rejoined unrestarted")
{
    if (::geteuid() != 0 || !std::filesystem::exists("/usr/sbin/ip")) {
        WARN("skipped: network namespaces need root and iproute2 (tools/setup.sh installs it)");
        return;
    }
    Netns ns;
    if (!ns.ok) {
        WARN("skipped: cannot make network namespaces and a veth pair here (ip netns add failed)");
        return;
    }
    const std::string dir = "/tmp/smx_it_hosts_" + std::to_string(::getpid());
    std::filesystem::create_directories(dir);
    const std::string qos = udpOnlyQos(dir);
    const std::string domain = std::to_string(smx::testing::testDomain("hosts_netns"));
    auto in = [&](const std::string& netns, std::vector<std::string> args) {
        std::vector<std::string> all = {"/usr/sbin/ip", "netns", "exec", netns, "/usr/bin/env", "SMX_QOS_FILE=" + qos};
        all.insert(all.end(), args.begin(), args.end());
        return all;
    };
    Child agentA(in(ns.a, {SMX_BIN, "agent", "--name", "a", "--domain", domain}), dir + "/agent_a.log");
    Child agentB(in(ns.b, {SMX_BIN, "agent", "--name", "b", "--domain", domain}), dir + "/agent_b.log");
    Child monitor(in(ns.a, {SMX_BIN, "monitor", "--json", "--domain", domain}), dir + "/monitor.log");
    REQUIRE(waitUntil([&] { return agentA.log().find("ready") != std::string::npos &&
                                   agentB.log().find("ready") != std::string::npos; },
                      10s));
    const std::string scenario = SMX_SOURCE_DIR "/tests/integration/scenarios/main_two_hosts.yaml";
    const std::string out = dir + "/eval_out";
    // smx run in namespace a; the simulator and segmenter run there, the verifier and evaluator in b.
    std::vector<std::string> runArgs = in(ns.a, {SMX_BIN, "run", scenario, "--domain", domain, "--set",
                                                 "evaluator.output_dir=" + out});
    runArgs.insert(runArgs.begin() + 4, {"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR});
    Child run(runArgs, dir + "/run.log");

    // End to end across the link: three pushes from b answered by the simulator in a, report written in b.
    std::map<std::string, nlohmann::json> st;
    const bool done = waitUntil(
        [&] {
            st = latest(monitor);
            return st.size() == 4 && st.count("verifier") && st["verifier"]["metrics"].value("done", "") == "true";
        },
        60s);
    INFO(run.log() << "\n--- agent a\n" << agentA.log() << "\n--- agent b\n" << agentB.log());
    REQUIRE(done);
    CHECK(std::filesystem::exists(out + "/report.json"));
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
    std::filesystem::remove_all(dir);
}
