// `smx monitor` from another process, with nothing but the domain id.
#include "process.h"

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <csignal>
#include <cstdio>
#include <cstring>
#include <set>
#include <sys/wait.h>

using namespace std::chrono_literals;
using smx::testing::Child;

TEST_CASE("smx monitor --once --json lists every component of a running scenario with state, rates and build id")
{
    smx::testing::ExampleRun example("monitor");
    const int domain = example.domain;
    Child& run = example.run;
    // Wait until the sink reports input, then take one look (no scenario file, only the domain).
    nlohmann::json j;
    bool flowing = false;
    for (int attempt = 0; attempt < 20 && !flowing; ++attempt) {
        auto r = smx::testing::runCommand({SMX_BIN, "monitor", "--once", "--json", "--domain", std::to_string(domain)}, 30s);
        INFO(r.out << "\n" << run.log());
        if (r.exitCode != 0) continue; // nothing seen yet
        j = nlohmann::json::parse(r.out);
        flowing = j["components"].size() == 3;
        for (const auto& c : j["components"]) {
            // Steady state: the first window of a host includes the time before it was connected.
            for (const auto& p : c["ports"]) flowing = flowing && p["rate_hz"].get<double>() > 80;
        }
    }
    INFO(j.dump(2) << "\n" << run.log());
    REQUIRE(flowing);
    CHECK(j["domain"] == domain);
    std::set<std::string> names;
    for (const auto& c : j["components"]) {
        names.insert(c["name"].get<std::string>());
        CHECK(c["state"] == "connected");
        CHECK(c["scenario"] == "ticker_relay");
        CHECK(c["stale"] == false);
        // The plugin file and its GNU build id.
        CHECK_THAT(c["build_id"].get<std::string>(), Catch::Matches("libsmx_examples_component\\.so@[0-9a-f]{16}"));
        CHECK(c["rss_bytes"].get<uint64_t>() > 0);
        for (const auto& p : c["ports"]) CHECK(p["rate_hz"].get<double>() == Approx(100.0).margin(20.0));
    }
    CHECK(names == std::set<std::string>{"ticker", "relay", "sink"});

    // Piped without --json: one plain line per component.
    auto plain = smx::testing::runCommand({SMX_BIN, "monitor", "--once", "--domain", std::to_string(domain)}, 30s);
    CHECK(plain.exitCode == 0);
    CHECK(std::count(plain.out.begin(), plain.out.end(), '\n') == 3);
    CHECK(plain.out.find("ticker_relay/relay/relay Relay connected") != std::string::npos);

    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
    // Nothing on the domain any more: --once exits 1 (statuses are gone with their writers).
    auto none = smx::testing::runCommand(
        {SMX_BIN, "monitor", "--once", "--wait", "0.5", "--domain", std::to_string(domain)}, 30s);
    INFO(none.out);
    CHECK(none.exitCode == 1);
}

TEST_CASE("smx topic bw reports the serialized size received and what the publisher sent")
{
    smx::testing::ExampleRun example("bw");
    Child& run = example.run;
    // The last report, a full window: "<topic>: received X kB/s (R msgs/s, S B each), sent Y (Z msgs/s), D dropped".
    const std::string last = example.lastReport("bw");
    INFO(last);
    const double received = std::stod(last.substr(last.find('(') + 1));
    const double sent = std::stod(last.substr(last.find('(', last.find("sent")) + 1));
    CHECK(received == Approx(100.0).margin(10.0));
    CHECK(sent == Approx(received).margin(5.0));
    CHECK(last.find(" B each") != std::string::npos);
    CHECK(last.find(" 0 dropped (0 total)") != std::string::npos);
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
}

TEST_CASE("smx component set changes a dynamic property from the next message on, bad requests change nothing")
{
    smx::testing::ExampleRun example("set");
    const int domain = example.domain;
    const std::string d = std::to_string(domain);
    Child& run = example.run;
    auto echo = [&](int n) {
        return smx::testing::runCommand({SMX_BIN, "topic", "echo", "/examples/ticks", "--count", std::to_string(n),
                                         "--domain", d}, 30s);
    };
    auto before = echo(3);
    INFO(before.out << "\n" << run.log());
    REQUIRE(before.exitCode == 0);
    CHECK(before.out.find("payload 64 bytes") != std::string::npos);

    // Bad requests: each named, exit 2 (1 for nobody answering), and the ticker goes on unchanged.
    auto notDynamic = smx::testing::runCommand({SMX_BIN, "component", "set", "ticker", "rate_hz=5", "--domain", d}, 30s);
    CHECK(notDynamic.exitCode == 2);
    CHECK(notDynamic.out.find("property 'rate_hz' of ticker (Ticker) is not dynamic") != std::string::npos);
    auto outOfRange =
        smx::testing::runCommand({SMX_BIN, "component", "set", "ticker", "payload_bytes=-3", "--domain", d}, 30s);
    CHECK(outOfRange.exitCode == 2);
    CHECK(outOfRange.out.find("ticker.payload_bytes=-3: value -3 is out of range") != std::string::npos);
    auto unknown = smx::testing::runCommand({SMX_BIN, "component", "set", "ticker", "colour=red", "--domain", d}, 30s);
    CHECK(unknown.exitCode == 2);
    CHECK(unknown.out.find("has no property 'colour'") != std::string::npos);
    auto nobody = smx::testing::runCommand(
        {SMX_BIN, "component", "set", "nobody", "x=1", "--timeout", "1", "--domain", d}, 30s);
    CHECK(nobody.exitCode == 1);
    CHECK(nobody.out.find("no host running 'nobody' answered") != std::string::npos);
    CHECK(echo(2).out.find("payload 64 bytes") != std::string::npos);

    // A good one: once the host has answered, every message has the new size.
    auto ok = smx::testing::runCommand({SMX_BIN, "component", "set", "ticker", "payload_bytes=1000", "--domain", d}, 30s);
    INFO(ok.out);
    REQUIRE(ok.exitCode == 0);
    CHECK(ok.out.find("ticker: payload_bytes = 1000") != std::string::npos);
    auto after = echo(5);
    CHECK(std::count(after.out.begin(), after.out.end(), '\n') == 5);
    CHECK(after.out.find("payload 64 bytes") == std::string::npos);
    size_t n = 0;
    for (size_t p = after.out.find("payload 1000 bytes"); p != std::string::npos; p = after.out.find("payload 1000 bytes", p + 1))
        ++n;
    CHECK(n == 5);
    // The monitor shows the property as it is now.
    auto mon = smx::testing::runCommand({SMX_BIN, "monitor", "--once", "--json", "--domain", d}, 30s);
    const auto j = nlohmann::json::parse(mon.out);
    for (const auto& c : j["components"])
        if (c["name"] == "ticker") CHECK(c["properties"]["payload_bytes"] == "1000");
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
    CHECK(run.log().find("property payload_bytes = 1000 (was 64)") != std::string::npos);
}

namespace {
// Width and height from a PNG file's IHDR chunk; (0, 0) when it is not a PNG.
std::pair<uint32_t, uint32_t> pngSize(const std::string& file)
{
    std::FILE* f = std::fopen(file.c_str(), "rb");
    if (!f) return {0, 0};
    unsigned char h[24] = {};
    const size_t n = std::fread(h, 1, sizeof h, f);
    std::fclose(f);
    if (n != sizeof h || std::memcmp(h, "\x89PNG\r\n\x1a\n", 8) != 0 || std::memcmp(h + 12, "IHDR", 4) != 0) return {0, 0};
    auto be = [&](int i) { return uint32_t(h[i]) << 24 | uint32_t(h[i + 1]) << 16 | uint32_t(h[i + 2]) << 8 | h[i + 3]; };
    return {be(16), be(20)};
}
} // namespace

TEST_CASE("smx view writes a streaming cloud's colours, depth and ground-truth labels as PNG, other types are refused")
{
    const int domain = smx::testing::testDomain("view");
    const std::string d = std::to_string(domain);
    Child run({SMX_BIN, "run", SMX_TEST_DATA "/good_simulator_stream.yaml", "--domain", d}, "/tmp/smx_it_view.log");
    for (const auto& [topic, what] : std::vector<std::pair<std::string, std::string>>{
             {"/camera/points", "auto"}, {"/camera/points", "depth"}, {"/camera/ground_truth", "labels"}}) {
        const std::string out = "/tmp/smx_it_view_" + what + ".png";
        std::remove(out.c_str());
        auto r = smx::testing::runCommand(
            {SMX_BIN, "view", topic, "-o", out, "--what", what, "--wait", "20", "--domain", d}, 60s);
        INFO(topic << " " << what << ": " << r.out << "\n" << run.log());
        CHECK(r.exitCode == 0);
        CHECK(r.out.find("640x480 picture of") != std::string::npos);
        CHECK(pngSize(out) == std::pair<uint32_t, uint32_t>{640, 480});
    }
    auto wrong = smx::testing::runCommand({SMX_BIN, "view", "/robot/hand", "--wait", "20", "--domain", d}, 60s);
    CHECK(wrong.exitCode == 2);
    CHECK(wrong.out.find("carries smx::msg::HandPose") != std::string::npos);
    auto none = smx::testing::runCommand({SMX_BIN, "view", "/nothing", "--wait", "1", "--domain", d}, 30s);
    CHECK(none.exitCode == 1);
    CHECK(none.out.find("no publisher of '/nothing'") != std::string::npos);
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
}
