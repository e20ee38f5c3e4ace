// DDS Security (issue 9): two scenarios run with `smx run --secure`, with the identities and signed
// documents config/security/smx-security.sh makes from them. A participant without a certificate sees
// none of their topics; one with a certificate but no permission for a topic can neither read nor
// write it; the permitted ones work, and the monitor works with its identity.
#include "monitor_json.h"
#include "process.h"

#include <smx/dds.h>
#include <smx/msg/types.h>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

using namespace std::chrono_literals;
using smx::testing::Child;
using smx::testing::logShows;

namespace {

const std::string kScript = SMX_SOURCE_DIR "/config/security/smx-security.sh";

// The security directory of a scenario, made once per run of the tests.
std::string securityFor(const std::string& scenario, const std::string& name)
{
    const std::string dir = "/tmp/smx_it_security_" + std::to_string(::getpid()) + "_" + name;
    std::filesystem::remove_all(dir);
    auto r = smx::testing::runCommand({"/usr/bin/env", "SMX=" SMX_BIN, kScript, scenario, dir, "--identity", "stranger"}, 60s);
    INFO(r.out);
    REQUIRE(r.exitCode == 0);
    return dir;
}

// `smx monitor --once --json` as `identity` (empty: no security at all).
nlohmann::json monitorAs(const std::string& dir, const std::string& identity, int domain, int* exitCode = nullptr)
{
    std::vector<std::string> args = {"/usr/bin/env"};
    if (!identity.empty()) args.insert(args.end(), {"SMX_SECURITY=" + dir, "SMX_IDENTITY=" + identity});
    args.insert(args.end(), {SMX_BIN, "monitor", "--once", "--json", "--domain", std::to_string(domain)});
    auto r = smx::testing::runCommand(args, 30s);
    if (exitCode) *exitCode = r.exitCode;
    if (r.exitCode != 0) return nlohmann::json::object();
    return nlohmann::json::parse(r.out, nullptr, false);
}

// Every topic and participant a plain (unsecured) participant discovers on the domain.
class Spy : public eprosima::fastdds::dds::DomainParticipantListener
{
  public:
    void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        topics_.insert(info.info.topicName().to_string());
    }
    void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                 eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        topics_.insert(info.info.topicName().to_string());
    }
    std::set<std::string> topics()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return topics_;
    }

  private:
    std::mutex mutex_;
    std::set<std::string> topics_;
};

// Sets the security environment of this process for one scope (participants made in it use it).
struct AsIdentity
{
    AsIdentity(const std::string& dir, const std::string& identity)
    {
        setenv("SMX_SECURITY", dir.c_str(), 1);
        setenv("SMX_IDENTITY", identity.c_str(), 1);
    }
    ~AsIdentity()
    {
        unsetenv("SMX_SECURITY");
        unsetenv("SMX_IDENTITY");
    }
};

// What a participant of this process discovers and gets in `seconds`, as a spy without security.
std::set<std::string> spyTopics(int domain, std::chrono::seconds seconds)
{
    Spy spy;
    smx::dds::Participant p(domain, smx::dds::kParticipantProfile, &spy,
                            eprosima::fastdds::dds::StatusMask::none());
    std::this_thread::sleep_for(seconds);
    return spy.topics();
}

// Whether `create` on a participant of its own succeeds (security refuses with a runtime_error).
template <class Create> bool canCreate(int domain, Create create)
{
    smx::dds::Participant p(domain);
    try {
        create(p);
        return true;
    } catch (const std::runtime_error&) {
        return false;
    }
}

bool canCreateReader(int domain, const std::string& topic, const smx::msg::MessageType& type)
{
    return canCreate(domain, [&](smx::dds::Participant& p) { p.createReader(topic, type); });
}

bool canCreateWriter(int domain, const std::string& topic, const smx::msg::MessageType& type)
{
    return canCreate(domain, [&](smx::dds::Participant& p) { p.createWriter(topic, type); });
}

// False, with a warning, where openssl is missing (the identities are made with it).
bool haveOpenssl()
{
    if (std::system("command -v openssl > /dev/null") == 0) return true;
    WARN("skipped: openssl is not installed (tools/setup.sh installs it)");
    return false;
}

}  // namespace

TEST_CASE("secure ticker_relay: strangers see and touch nothing, the flow and the monitor work")
{
    if (!haveOpenssl()) return;
    const std::string scenario = SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml";
    const std::string dir = securityFor(scenario, "ticker_relay");
    for (const char* id : {"ticker", "relay", "sink", "monitor", "stranger"})
        CHECK(std::filesystem::exists(dir + "/identities/" + id + "/permissions.p7s"));
    // The spy itself works: without --secure it discovers the scenario's topics.
    {
        const int plain = smx::testing::testDomain("security_plain");
        Child open({SMX_BIN, "run", scenario, "--domain", std::to_string(plain)}, "/tmp/smx_it_security_plain.log");
        const std::set<std::string> seen = spyTopics(plain, 4s);
        INFO(open.log());
        CHECK(seen.count("/examples/ticks") == 1);
        CHECK(seen.count("smx/monitor/status") == 1);
        open.signal(SIGINT);
        REQUIRE(open.wait(15s));
    }
    // This run takes its security from the scenario (`security:`, relative to the file), not from --secure:
    // a scenario that includes ticker_relay and names the directory beside it.
    const std::string secured = dir + ".yaml";
    {
        std::ofstream f(secured);
        f << "scenario: ticker_relay_secure\ninclude: " << scenario << "\nsecurity: "
          << std::filesystem::path(dir).filename().string() << "\n";
    }
    const int domain = smx::testing::testDomain("security_ticker_relay");
    // First the hosts authenticate each other and connect, one at a time (smx run, itself the identity
    // "monitor", starts a host once those before it have matched it: Fast DDS 2.9.1 races when several
    // participants authenticate at once), then the monitor identity sees all three, connected, with
    // messages flowing through the relay. One run, no retry.
    auto run = std::make_unique<Child>(std::vector<std::string>{SMX_BIN, "run", secured, "--domain", std::to_string(domain)},
                                       "/tmp/smx_it_security_run.log");
    nlohmann::json j;
    bool flowing = false;
    if (logShows(*run, "all 3 components connected", 40s)) {
        for (int poll = 0; poll < 30 && !flowing; ++poll) {
            j = monitorAs(dir, "monitor", domain);
            flowing = smx::testing::allFlowing(j, 3, 50);
            if (!flowing) std::this_thread::sleep_for(500ms);
        }
    }
    INFO(j.dump(2) << "\n" << run->log());
    REQUIRE(flowing);

    // Without a certificate: no smx topic is discovered, and the monitor sees nothing.
    const std::set<std::string> seen = spyTopics(domain, 4s);
    for (const std::string& t : seen) CHECK(t.rfind("smx/", 0) != 0);
    CHECK(seen.count("/examples/ticks") == 0);
    CHECK(seen.count("/examples/relayed") == 0);
    int plainExit = 0;
    monitorAs("", "", domain, &plainExit);
    CHECK(plainExit == 1);  // nothing on the domain for it

    // A valid certificate without permissions: neither reads nor writes a topic of the scenario, nor
    // the monitor's.
    {
        AsIdentity as(dir, "stranger");
        CHECK_FALSE(canCreateReader(domain, "/examples/relayed", smx::msg::typeOf<smx::msg::Payload>()));
        CHECK_FALSE(canCreateWriter(domain, "/examples/ticks", smx::msg::typeOf<smx::msg::Payload>()));
        CHECK_FALSE(canCreateReader(domain, "smx/monitor/status", smx::msg::typeOf<smx::msg::ComponentStatus>()));
        CHECK_FALSE(canCreateWriter(domain, "smx/control", smx::msg::typeOf<smx::msg::Control>()));
    }
    // The monitor may read the status but not the data, nor write it.
    {
        AsIdentity as(dir, "monitor");
        CHECK(canCreateReader(domain, "smx/monitor/status", smx::msg::typeOf<smx::msg::ComponentStatus>()));
        CHECK_FALSE(canCreateReader(domain, "/examples/relayed", smx::msg::typeOf<smx::msg::Payload>()));
        CHECK_FALSE(canCreateWriter(domain, "/examples/ticks", smx::msg::typeOf<smx::msg::Payload>()));
    }
    run->signal(SIGINT);
    REQUIRE(run->wait(15s));
}

TEST_CASE("secure main scenario: the deliverable's flow runs end to end with every host authenticated")
{
    if (!haveOpenssl()) return;
    const std::string scenario = SMX_SOURCE_SCENARIOS "/lccp_push_verification.yaml";
    const std::string dir = securityFor(scenario, "main");
    const int domain = smx::testing::testDomain("security_main");
    const std::string out = dir + "/eval_out";
    // From the source tree: the scenario's scene file is relative to it. The verifier pushes three
    // times and is done (its log line through smx run), and the evaluator writes its report when the
    // verified object reaches it. The hosts join one at a time (smx run), so that no burst of secure
    // participants authenticating at once meets Fast DDS 2.9.1's handshake races. One run, no retry.
    auto run = std::make_unique<Child>(
        std::vector<std::string>{"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR, SMX_BIN, "run", scenario, "--secure", dir,
                                 "--domain", std::to_string(domain), "--set", "evaluator.output_dir=" + out, "--keep-running"},
        "/tmp/smx_it_security_main.log");
    const bool finished = logShows(*run, "done after 3 pushes", 60s);
    // The report is written when the verified object reaches the evaluator, which can be after
    // the verifier says it is done.
    for (int i = 0; finished && i < 50 && !std::filesystem::exists(out + "/report.json"); ++i)
        std::this_thread::sleep_for(200ms);
    const bool reported = finished && std::filesystem::exists(out + "/report.json");
    INFO(run->log());
    REQUIRE(finished);
    bool done = false;
    nlohmann::json j;
    for (int attempt = 0; attempt < 20 && !done; ++attempt) {
        j = monitorAs(dir, "monitor", domain);
        for (const auto& c : j.value("components", nlohmann::json::array())) {
            if (c["name"] != "verifier") continue;
            done = c.contains("metrics") && c["metrics"].value("done", "") == "true";
        }
        if (!done) std::this_thread::sleep_for(500ms);
    }
    INFO(j.dump(2) << "\n" << run->log());
    REQUIRE(done);
    CHECK(reported);
    // Nothing of it is visible without a certificate.
    const std::set<std::string> seen = spyTopics(domain, 3s);
    CHECK(seen.count("/camera/points") == 0);
    CHECK(seen.count("/robot/push") == 0);
    CHECK(seen.count("smx/monitor/status") == 0);
    run->signal(SIGINT);
    REQUIRE(run->wait(15s));
}

TEST_CASE("secure two-host main scenario: smx run and an smx agent per machine, each with its own identity")
{
    if (std::system("command -v openssl > /dev/null") != 0) FAIL("openssl is not installed (tools/setup.sh installs it)");
    // hosts: {a: [simulator, segmenter], b: [verifier, evaluator]}: identities agent_a and agent_b
    // beside the groups' and monitor's. Both agents on this machine (names, not network, tell them apart).
    const std::string scenario = SMX_SOURCE_DIR "/tests/integration/scenarios/main_two_hosts.yaml";
    const std::string dir = securityFor(scenario, "two_hosts");
    CHECK(std::filesystem::exists(dir + "/identities/agent_a/cert.pem"));
    CHECK(std::filesystem::exists(dir + "/identities/agent_b/permissions.p7s"));
    const std::string domain = std::to_string(smx::testing::testDomain("security_two_hosts"));
    // An agent whose name is not a machine of the scenario has no identity: refused, naming it.
    {
        auto r = smx::testing::runCommand({SMX_BIN, "agent", "--name", "c", "--secure", dir, "--domain", domain}, 20s);
        INFO(r.out);
        CHECK(r.exitCode == 2);
        CHECK(r.out.find("identity 'agent_c'") != std::string::npos);
        CHECK(r.out.find("is 'c' a machine of the scenario's hosts:?") != std::string::npos);
    }
    Child agentA({SMX_BIN, "agent", "--name", "a", "--secure", dir, "--domain", domain}, dir + "/agent_a.log");
    Child agentB({SMX_BIN, "agent", "--name", "b", "--secure", dir, "--domain", domain}, dir + "/agent_b.log");
    REQUIRE(logShows(agentA, "ready", 20s));
    REQUIRE(logShows(agentB, "ready", 20s));
    const std::string out = dir + "/eval_out";
    Child run({"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR, SMX_BIN, "run", scenario, "--secure", dir, "--domain", domain,
               "--set", "evaluator.output_dir=" + out},
              dir + "/run.log");
    // Up to 3 starts of 15 s per host when one has not matched (smx run; Fast DDS 2.9.1 handshake races).
    const bool finished = logShows(agentB, "done after 3 pushes", 150s);
    for (int i = 0; finished && i < 50 && !std::filesystem::exists(out + "/report.json"); ++i)
        std::this_thread::sleep_for(200ms);
    INFO(run.log() << "\n--- agent a\n" << agentA.log() << "\n--- agent b\n" << agentB.log());
    REQUIRE(finished);
    CHECK(std::filesystem::exists(out + "/report.json"));
    CHECK(run.log().find("host 'a': started process group 'simulator'") != std::string::npos);
    CHECK(run.log().find("host 'b': started process group 'verifier'") != std::string::npos);
    // Nothing of it is visible without a certificate.
    const std::set<std::string> seen = spyTopics(std::stoi(domain), 3s);
    CHECK(seen.count("/camera/points") == 0);
    CHECK(seen.count("smx/control") == 0);
    run.signal(SIGINT);
    CHECK(run.wait(30s));
    CHECK(run.log().find("host 'b': stopped process group 'verifier'") != std::string::npos);
    agentA.signal(SIGINT);
    agentB.signal(SIGINT);
    CHECK(agentA.wait(10s));
    CHECK(agentB.wait(10s));
}

TEST_CASE("security: a scenario's security directory that lacks a file is named with the key's place")
{
    const std::string dir = "/tmp/smx_it_security_missing_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/secured.yaml";
    {
        std::ofstream f(file);
        f << "scenario: secured\ninclude: " SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml\nsecurity: nowhere\n";
    }
    auto r = smx::testing::runCommand({SMX_BIN, "run", file}, 20s);
    INFO(r.out);
    CHECK(r.exitCode == 2);
    CHECK(r.out.find(file + ":3:11: security: SMX_SECURITY=" + dir + "/nowhere, identity 'monitor': " + dir +
                     "/nowhere/ca.pem not found (make it with config/security/smx-security.sh") != std::string::npos);
    std::filesystem::remove_all(dir);
}
