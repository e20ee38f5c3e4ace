// smx swap over real processes: the example Relay replaced while the Ticker streams at 100 Hz.
#include "process.h"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <csignal>

using namespace std::chrono_literals;
using smx::testing::Child;

namespace {

// The component's entry of `smx monitor --once --json`.
nlohmann::json statusOf(int domain, const std::string& name)
{
    auto r = smx::testing::runCommand({SMX_BIN, "monitor", "--once", "--json", "--domain", std::to_string(domain)}, 30s);
    if (r.exitCode != 0) return {};
    const nlohmann::json all = nlohmann::json::parse(r.out);
    for (const auto& c : all["components"]) {
        if (c["name"] == name) return c;
    }
    return {};
}

nlohmann::json port(const nlohmann::json& status, const std::string& name)
{
    for (const auto& p : status["ports"]) {
        if (p["name"] == name) return p;
    }
    return {};
}

// Waits until the component's status satisfies `pred` (statuses come at 1 Hz and on changes).
nlohmann::json waitStatus(int domain, const std::string& name, const std::function<bool(const nlohmann::json&)>& pred)
{
    nlohmann::json s;
    for (int i = 0; i < 30; ++i) {
        s = statusOf(domain, name);
        if (!s.is_null() && pred(s)) return s;
    }
    return s;
}

}  // namespace

TEST_CASE("smx swap replaces the Relay between two messages: nothing lost, state carried, new build id shown")
{
    smx::testing::ExampleRun example("swap");
    const int domain = example.domain;
    const std::string d = std::to_string(domain);
    Child& run = example.run;
    auto flowing = [](const nlohmann::json& s) { return s["state"] == "connected" && port(s, "in")["count"] > 50; };
    nlohmann::json sink = waitStatus(domain, "sink", flowing);
    INFO(run.log());
    REQUIRE(flowing(sink));
    const std::string original = statusOf(domain, "relay")["build_id"];
    CHECK_THAT(original, Catch::Matches("libsmx_examples_component\\.so@[0-9a-f]{16}"));

    // No arguments: a fresh copy of the same plugin file.
    auto same = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--domain", d}, 60s);
    INFO(same.out);
    REQUIRE(same.exitCode == 0);
    CHECK_THAT(same.out, Catch::Contains("relay: swapped " + original + " -> " + original));
    nlohmann::json relay = waitStatus(domain, "relay", [](const nlohmann::json& s) { return s["swaps"] == 1; });
    CHECK(relay["state"] == "connected");
    CHECK(relay["previous_build_id"] == original);

    // Another build of the type: its build id, its metric, and the state carried across a second swap.
    const std::string good = SMX_TEST_PLUGIN_DIR "/libsmx_swap_relay.so";
    auto other = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--library", good, "--domain", d}, 60s);
    INFO(other.out);
    REQUIRE(other.exitCode == 0);
    relay = waitStatus(domain, "relay", [](const nlohmann::json& s) {
        return s["swaps"] == 2 && s["metrics"].contains("relayed") && std::stoi(s["metrics"]["relayed"].get<std::string>()) > 20;
    });
    INFO(relay.dump(2));
    CHECK_THAT(relay["build_id"].get<std::string>(), Catch::Matches("libsmx_swap_relay\\.so@[0-9a-f]{16}"));
    CHECK(relay["previous_build_id"] == original);
    CHECK(relay["metrics"]["variant"] == "smx_swap_relay");
    const int relayedBefore = std::stoi(relay["metrics"]["relayed"].get<std::string>());
    auto again = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--library", good, "--domain", d}, 60s);
    REQUIRE(again.exitCode == 0);
    relay = waitStatus(domain, "relay", [](const nlohmann::json& s) { return s["swaps"] == 3; });
    // restoreState: the new instance goes on counting from where the old one was.
    CHECK(std::stoi(relay["metrics"]["relayed"].get<std::string>()) >= relayedBefore);

    // A build whose onConnect throws: refused, and the running instance goes on.
    const std::string failing = SMX_TEST_PLUGIN_DIR "/libsmx_swap_test_components.so";
    auto bad = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--library", failing, "--domain", d}, 60s);
    INFO(bad.out);
    CHECK(bad.exitCode == 1);
    CHECK_THAT(bad.out, Catch::Contains("failed in onConnect: thrown in onConnect by smx_swap_test_components"));
    CHECK_THAT(bad.out, Catch::Contains("goes on"));
    const uint64_t countAfterRefusal = port(statusOf(domain, "sink"), "in")["count"];
    nlohmann::json stillRunning = waitStatus(domain, "sink", [&](const nlohmann::json& s) {
        return port(s, "in")["count"].get<uint64_t>() > countAfterRefusal + 50;
    });
    CHECK(port(stillRunning, "in")["count"].get<uint64_t>() > countAfterRefusal + 50);
    relay = statusOf(domain, "relay");
    CHECK(relay["state"] == "connected");
    CHECK(relay["swaps"] == 3);
    CHECK_THAT(relay["build_id"].get<std::string>(), Catch::StartsWith("libsmx_swap_relay.so@"));
    CHECK(relay["metrics"]["variant"] == "smx_swap_relay");

    // Bad requests name what is wrong and change nothing.
    auto noType = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--type", "Nope", "--library", good, "--domain", d}, 60s);
    CHECK(noType.exitCode == 1);
    CHECK_THAT(noType.out, Catch::Contains("registers no type 'Nope' (it registers: Relay)"));
    auto wrongPorts = smx::testing::runCommand(
        {SMX_BIN, "swap", "relay", "--type", "TabletopSimulator", "--library", SMX_PLUGIN_BUILD_DIR "/libsmx_simulator_component.so", "--domain", d}, 60s);
    CHECK(wrongPorts.exitCode == 1);
    CHECK_THAT(wrongPorts.out, Catch::Contains("TabletopSimulator declares input 'push', which the running Relay has not"));
    auto missing = smx::testing::runCommand({SMX_BIN, "swap", "relay", "--library", "/nonexistent/libx.so", "--domain", d}, 30s);
    CHECK(missing.exitCode == 2);
    CHECK_THAT(missing.out, Catch::Contains("--library /nonexistent/libx.so: no such file"));
    auto nobody = smx::testing::runCommand({SMX_BIN, "swap", "nobody", "--timeout", "1", "--domain", d}, 30s);
    CHECK(nobody.exitCode == 1);
    CHECK_THAT(nobody.out, Catch::Contains("no host running 'nobody' answered"));

    // Through all of it the sink saw every tick: no gap in the relay's sequence numbers.
    sink = statusOf(domain, "sink");
    INFO(sink.dump(2));
    CHECK(port(sink, "in")["drops"] == 0);
    CHECK(port(statusOf(domain, "relay"), "in")["drops"] == 0);
    CHECK(sink["state"] == "connected");
    run.signal(SIGINT);
    CHECK(run.wait(15s));
}
