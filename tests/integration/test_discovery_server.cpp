// Discovery through a Fast DDS discovery server (issue 9): `fast-discovery-server` (Debian's
// fastdds-tools) instead of multicast, with `smx run --discovery-server` and $SMX_DISCOVERY_SERVER.
// The run's hosts find each other through the server; a monitor that is a client of the same server
// sees them; a participant on multicast alone does not; while the server is down a new monitor finds
// nothing, and when it is back the running hosts are found again without restarting anything.
#include "monitor_json.h"
#include "process.h"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <cstdlib>
#include <thread>

using namespace std::chrono_literals;
using smx::testing::Child;
using smx::testing::logShows;

namespace {

// `smx monitor --once --json`, with $SMX_DISCOVERY_SERVER `servers` (empty: multicast).
nlohmann::json monitorVia(const std::string& servers, int domain, int* exitCode = nullptr)
{
    std::vector<std::string> args = {"/usr/bin/env", "-u", "SMX_DISCOVERY_SERVER", "-u", "ROS_DISCOVERY_SERVER"};
    if (!servers.empty()) args.push_back("SMX_DISCOVERY_SERVER=" + servers);
    args.insert(args.end(), {SMX_BIN, "monitor", "--once", "--json", "--domain", std::to_string(domain)});
    auto r = smx::testing::runCommand(args, 30s);
    if (exitCode) *exitCode = r.exitCode;
    if (r.exitCode != 0) return nlohmann::json::object();
    return nlohmann::json::parse(r.out, nullptr, false);
}

// The three components of ticker_relay connected, each port above 50 Hz.
bool flowing(const nlohmann::json& j) { return smx::testing::allFlowing(j, 3, 50); }

}  // namespace

TEST_CASE("discovery server: the run, the monitor and a restarted server, no multicast discovery")
{
    if (std::system("command -v fast-discovery-server > /dev/null") != 0) {
        WARN("skipped: fast-discovery-server is not installed (Debian's fastdds-tools; tools/setup.sh installs it)");
        return;
    }
    const int domain = smx::testing::testDomain("discovery_server");
    const std::string port = std::to_string(21000 + domain);
    const std::string servers = "127.0.0.1:" + port;
    auto server = std::make_unique<Child>(
        std::vector<std::string>{"/usr/bin/env", "fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port},
        "/tmp/smx_it_discovery_server.log");
    const std::string scenario = SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml";
    Child run({"/usr/bin/env", "-u", "ROS_DISCOVERY_SERVER", SMX_BIN, "run", scenario, "--discovery-server", servers,
               "--domain", std::to_string(domain)},
              "/tmp/smx_it_discovery_run.log");
    {
        INFO(run.log() << "\n" << server->log());
        REQUIRE(logShows(run, "all 3 components connected", 30s));
    }
    nlohmann::json j;
    for (int attempt = 0; attempt < 20 && !flowing(j); ++attempt) j = monitorVia(servers, domain);
    {
        INFO(j.dump(2) << "\n" << run.log());
        REQUIRE(flowing(j));
    }

    // On multicast alone nothing of it is found: the hosts announce themselves to the server only.
    int plainExit = 0;
    monitorVia("", domain, &plainExit);
    CHECK(plainExit == 1);

    // The server goes: what is connected stays connected, but a newcomer finds nobody ...
    server->signal(SIGINT);
    REQUIRE(server->wait(10s));
    server.reset();
    int downExit = 0;
    monitorVia(servers, domain, &downExit);
    CHECK(downExit == 1);
    // ... and when it is back, the clients announce themselves to it again: the same hosts, not restarted.
    server = std::make_unique<Child>(
        std::vector<std::string>{"/usr/bin/env", "fast-discovery-server", "-i", "0", "-l", "127.0.0.1", "-p", port},
        "/tmp/smx_it_discovery_server2.log");
    j = nlohmann::json::object();
    for (int attempt = 0; attempt < 20 && !flowing(j); ++attempt) j = monitorVia(servers, domain);
    {
        INFO(j.dump(2) << "\n" << run.log());
        CHECK(flowing(j));
        CHECK(run.log().find("restart") == std::string::npos);
    }
    CHECK(run.interrupt(20s) == 0);
}

TEST_CASE("discovery server: an address list that cannot be read is named, exit 2")
{
    auto r = smx::testing::runCommand({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml",
                                       "--discovery-server", "not an address:99999999"},
                                      20s);
    INFO(r.out);
    CHECK(r.exitCode == 2);
    // (Fast DDS's own error line may come in between.)
    CHECK(r.out.find("--discovery-server: SMX_DISCOVERY_SERVER='not an address:99999999' is not a list of discovery "
                     "servers 'ip[:port];...'") != std::string::npos);
}
