// `smx record` from another process: an MCAP file of what flowed, nothing lost.
#include "process.h"

#include <smx/mcap.h>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <csignal>
#include <map>
#include <unistd.h>

using namespace std::chrono_literals;
using smx::testing::Child;

TEST_CASE("smx record writes every message of the named topics, in sequence, into a valid MCAP file")
{
    const int domain = smx::testing::testDomain("record");
    const std::string d = std::to_string(domain);
    Child run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--domain", d}, "/tmp/smx_it_record.log");
    const std::string file = "/tmp/smx_it_record_" + std::to_string(::getpid()) + ".mcap";
    auto r = smx::testing::runCommand(
        {SMX_BIN, "record", "/examples/ticks", "/examples/relayed", "-o", file, "--duration", "4", "--domain", d}, 60s);
    INFO(r.out << "\n" << run.log());
    REQUIRE(r.exitCode == 0);
    CHECK(r.out.find("recording /examples/ticks (smx::msg::Payload)") != std::string::npos);

    std::map<std::string, std::vector<uint32_t>> seqs;
    std::map<std::string, size_t> sizes;
    const smx::mcap::FileSummary s = smx::mcap::read(file, [&](const smx::mcap::Channel& c, const smx::mcap::Message& m) {
        seqs[c.topic].push_back(m.sequence);
        sizes[c.topic] = m.data.size();
        CHECK(c.messageEncoding == "cdr");
        CHECK(m.publishTime <= m.logTime); // stamped when published, logged when it arrived
    });
    REQUIRE(seqs.size() == 2);
    for (const auto& [topic, v] : seqs) {
        INFO(topic);
        CHECK(v.size() > 200); // 100 Hz for most of 4 s
        for (size_t i = 1; i < v.size(); ++i) CHECK(v[i] == v[i - 1] + 1); // none lost, none twice
        // The CDR of a Payload: 4-byte encapsulation, header (source, seq, stamp, frame), 64 data bytes.
        CHECK(sizes[topic] > 64);
    }
    REQUIRE(s.hasStatistics);
    CHECK(s.statistics.messageCount == seqs["/examples/ticks"].size() + seqs["/examples/relayed"].size());
    REQUIRE(s.schemas.size() == 1);
    CHECK(s.schemas.begin()->second.name == "smx::msg::Payload");
    CHECK(s.schemas.begin()->second.encoding == "omgidl");
    CHECK(s.schemas.begin()->second.data.find("struct Payload") != std::string::npos);
    // The MCAP project's own reader (@mcap/core, installed by tools/setup.sh) agrees, CRCs checked.
    auto js = smx::testing::runCommand({"/usr/bin/env", "NODE_PATH=" SMX_NODE_MODULES, "node", SMX_MCAP_CHECK_JS, file}, 60s);
    INFO(js.out);
    REQUIRE(js.exitCode == 0);
    const auto j = nlohmann::json::parse(js.out.substr(js.out.find('{')));
    for (const auto& [topic, v] : seqs) {
        CHECK(j["stream_messages"][topic] == v.size());
        CHECK(j["indexed_messages"][topic] == v.size());
    }
    CHECK(j["statistics"] == s.statistics.messageCount);
    CHECK(j["records"]["Footer"] == 1);
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
    std::remove(file.c_str());

    // Nothing to record: exit 2; a file that cannot be written: exit 1, named.
    CHECK(smx::testing::runCommand({SMX_BIN, "record", "-o", file, "--domain", d}, 30s).exitCode == 2);
    auto bad = smx::testing::runCommand({SMX_BIN, "record", "--all", "-o", "/nonexistent/x.mcap", "--domain", d}, 30s);
    CHECK(bad.exitCode == 1);
    CHECK(bad.out.find("/nonexistent/x.mcap: cannot create") != std::string::npos);
}

TEST_CASE("smx replay publishes a recording again with its timing and its headers")
{
    const int recDomain = smx::testing::testDomain("replay_rec"), playDomain = smx::testing::testDomain("replay_play");
    Child run({SMX_BIN, "run", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--domain", std::to_string(recDomain)},
              "/tmp/smx_it_replay_run.log");
    const std::string file = "/tmp/smx_it_replay_" + std::to_string(::getpid()) + ".mcap";
    auto r = smx::testing::runCommand(
        {SMX_BIN, "record", "/examples/ticks", "-o", file, "--duration", "4", "--domain", std::to_string(recDomain)}, 60s);
    INFO(r.out << "\n" << run.log());
    REQUIRE(r.exitCode == 0);
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
    uint64_t recorded = 0;
    uint32_t firstSeq = 0;
    smx::mcap::read(file, [&](const smx::mcap::Channel&, const smx::mcap::Message& m) {
        if (recorded++ == 0) firstSeq = m.sequence;
    });
    REQUIRE(recorded > 200);

    // Replayed on another domain: a reader there sees the recorded rate, no gap, the ticker's headers.
    Child play({SMX_BIN, "replay", file, "--domain", std::to_string(playDomain), "--wait-subscribers", "1"},
               "/tmp/smx_it_replay_play.log");
    auto echo = smx::testing::runCommand(
        {SMX_BIN, "topic", "echo", "/examples/ticks", "--count", "150", "--domain", std::to_string(playDomain)}, 60s);
    INFO(echo.out << "\n" << play.log());
    REQUIRE(echo.exitCode == 0);
    CHECK(std::count(echo.out.begin(), echo.out.end(), '\n') == 150);
    // Headers as recorded: the ticker's source and consecutive sequence numbers.
    const std::string firstLine = echo.out.substr(0, echo.out.find('\n'));
    CHECK(firstLine.rfind("[ticker #", 0) == 0);
    const uint64_t a = std::stoull(firstLine.substr(9));
    const std::string lastLine = echo.out.substr(echo.out.rfind('\n', echo.out.size() - 2) + 1);
    const uint64_t b = std::stoull(lastLine.substr(9));
    CHECK(b - a == 149);
    CHECK(a >= firstSeq);
    REQUIRE(play.wait(30s));
    CHECK(play.log().find(fmt::format("published {} messages in 1 pass(es)", recorded)) != std::string::npos);
    std::remove(file.c_str());
}
