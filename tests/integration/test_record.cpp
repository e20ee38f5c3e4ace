// `smx record` from another process: an MCAP file of what flowed, nothing lost.
#include "process.h"

#include <smx/mcap.h>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <csignal>
#include <fstream>
#include <map>
#include <unistd.h>

using namespace std::chrono_literals;
using smx::testing::Child;

TEST_CASE("smx record writes every message of the named topics, in sequence, into a valid MCAP file")
{
    smx::testing::ExampleRun example("record");
    const int domain = example.domain;
    const std::string d = std::to_string(domain);
    Child& run = example.run;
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

namespace {

// A TabletopSimulator publishing its cloud, ground truth (LabeledPointCloud) and image; the cloud at 2 Hz.
std::string simulatorScenario()
{
    const std::string path = "/tmp/smx_it_foxglove_" + std::to_string(::getpid()) + ".yaml";
    std::ofstream(path) << "scenario: foxglove_views\ncomponents:\n  - name: simulator\n    type: TabletopSimulator\n"
                           "    properties: {scene: random, seed: 1, rate_hz: 2}\n"
                           "    outputs: {cloud: /fox/points, ground_truth: /fox/truth, image: /fox/image, hand: /fox/hand,"
                           " push_result: /fox/push_result}\n";
    return path;
}

using Messages = std::map<std::string, std::map<uint32_t, std::vector<uint8_t>>>; // topic -> sequence -> CDR

Messages messagesOf(const std::string& file, smx::mcap::FileSummary* summary = nullptr)
{
    Messages m;
    auto s = smx::mcap::read(file, [&](const smx::mcap::Channel& c, const smx::mcap::Message& msg) {
        m[c.topic][msg.sequence] = msg.data;
    });
    if (summary) *summary = s;
    return m;
}

} // namespace

TEST_CASE("smx record writes Foxglove views beside the smx channels, which stay as without them, and Foxglove decoders read all")
{
    const std::string d = std::to_string(smx::testing::testDomain("foxglove_record"));
    Child run({"/usr/bin/env", "SMX_PLUGIN_PATH=" SMX_PLUGIN_BUILD_DIR, SMX_BIN, "run", simulatorScenario(), "--domain", d},
              "/tmp/smx_it_foxglove_run.log");
    REQUIRE(smx::testing::logShows(run, "all 1 components connected", 60s));
    const std::string stem = "/tmp/smx_it_foxglove_" + std::to_string(::getpid());
    const std::vector<std::string> topics{"/fox/points", "/fox/truth", "/fox/image"};
    // Two recorders at once, of the same samples: with the views (the default) and without.
    std::vector<std::string> with{SMX_BIN, "record"}, without{SMX_BIN, "record"};
    for (const auto& t : topics) with.push_back(t), without.push_back(t);
    for (const char* a : {"--duration", "5", "--domain"}) with.push_back(a), without.push_back(a);
    with.insert(with.end(), {d, "-o", stem + "_with.mcap"});
    without.insert(without.end(), {d, "-o", stem + "_without.mcap", "--no-foxglove"});
    Child recWithout(without, "/tmp/smx_it_foxglove_without.log");
    auto r = smx::testing::runCommand(with, 60s);
    INFO(r.out << "\n" << run.log());
    REQUIRE(r.exitCode == 0);
    REQUIRE(recWithout.wait(30s));
    INFO(recWithout.log());
    CHECK(r.out.find("recording /fox/points (smx::msg::PointCloud), its Foxglove view on /fox/points/foxglove "
                     "(foxglove::PointCloud)") != std::string::npos);
    CHECK(r.out.find("smx record: plus ") != std::string::npos);
    CHECK(recWithout.log().find("Foxglove") == std::string::npos);

    smx::mcap::FileSummary sw, so;
    const Messages a = messagesOf(stem + "_with.mcap", &sw), b = messagesOf(stem + "_without.mcap", &so);
    // The views: one per smx message, on <topic>/foxglove, with Foxglove's schema names and smx_foxglove_of.
    std::map<std::string, std::string> schemaOf;
    for (const auto& [id, c] : sw.channels) {
        schemaOf[c.topic] = sw.schemas.at(c.schemaId).name;
        if (c.topic.size() > 9 && c.topic.substr(c.topic.size() - 9) == "/foxglove") {
            CHECK(c.metadata.at("smx_foxglove_of") + "/foxglove" == c.topic);
            CHECK(c.metadata.count("smx_type") == 0);
        }
    }
    CHECK(schemaOf["/fox/points/foxglove"] == "foxglove::PointCloud");
    CHECK(schemaOf["/fox/truth/foxglove"] == "foxglove::PointCloud");
    CHECK(schemaOf["/fox/image/foxglove"] == "foxglove::RawImage");
    CHECK(so.channels.size() == 3);
    for (const auto& t : topics) {
        INFO(t);
        REQUIRE(a.count(t));
        REQUIRE(a.count(t + "/foxglove"));
        CHECK(a.at(t).size() >= 1);
        CHECK(a.at(t + "/foxglove").size() == a.at(t).size());
        CHECK(schemaOf[t].rfind("smx::msg::", 0) == 0);
        // The smx channel's messages as without the views, byte for byte (those both recorders got).
        size_t same = 0;
        for (const auto& [seq, data] : a.at(t)) {
            if (!b.count(t)) break;
            auto other = b.at(t).find(seq);
            if (other != b.at(t).end()) {
                CHECK(other->second == data);
                ++same;
            }
        }
        CHECK(same >= 1);
    }
    // Foxglove's own decoders (@foxglove/omgidl-parser, -serialization; tools/setup.sh): every schema
    // parsed, every message decoded, each view the same points and colours as its cloud.
    auto js = smx::testing::runCommand(
        {"/usr/bin/env", "NODE_PATH=" SMX_NODE_MODULES, "node", SMX_FOXGLOVE_CHECK_JS, stem + "_with.mcap", "--expect-views", "3"}, 120s);
    INFO(js.out);
    REQUIRE(js.exitCode == 0);
    const auto j = nlohmann::json::parse(js.out.substr(js.out.find('{')));
    CHECK(j["views"]["/fox/points/foxglove"]["compared"] == a.at("/fox/points").size());
    CHECK(j["views"]["/fox/truth/foxglove"]["compared"] == a.at("/fox/truth").size());
    CHECK(j["points_compared"].get<uint64_t>() > 100000);
    CHECK(j["dropped"].get<uint64_t>() > 0); // the simulator's clouds have NaN pixels (no surface)
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));
    std::remove((stem + "_without.mcap").c_str());

    // smx replay publishes the smx topics only: on another domain, no <topic>/foxglove appears.
    const std::string p = std::to_string(smx::testing::testDomain("foxglove_replay"));
    Child play({SMX_BIN, "replay", stem + "_with.mcap", "--loop", "--domain", p, "--wait-subscribers", "0"},
               "/tmp/smx_it_foxglove_replay.log");
    auto list = smx::testing::runCommand({SMX_BIN, "topic", "list", "--domain", p, "--wait", "4"}, 60s);
    INFO(list.out << "\n" << play.log());
    CHECK(list.out.find("/fox/points") != std::string::npos);
    CHECK(list.out.find("/fox/truth") != std::string::npos);
    CHECK(list.out.find("/foxglove") == std::string::npos);
    CHECK(play.log().find("(3 Foxglove view channel(s) not replayed)") != std::string::npos);
    play.signal(SIGINT);
    REQUIRE(play.wait(20s));
    auto onlyView = smx::testing::runCommand(
        {SMX_BIN, "replay", stem + "_with.mcap", "--topics", "/fox/points/foxglove", "--domain", p}, 30s);
    CHECK(onlyView.exitCode == 2);
    CHECK(onlyView.out.find("'/fox/points/foxglove' is a Foxglove view of /fox/points, for viewing only: not replayed") !=
          std::string::npos);
    std::remove((stem + "_with.mcap").c_str());
}

TEST_CASE("smx convert --foxglove adds the views to a recording and copies the rest, and its errors name the file")
{
    const std::string stem = "/tmp/smx_it_convert_" + std::to_string(::getpid());
    // A recording without views: the ticker's Payloads (no view) and a simulator cloud.
    const std::string d = std::to_string(smx::testing::testDomain("foxglove_convert"));
    Child run({"/usr/bin/env", "SMX_PLUGIN_PATH=" SMX_PLUGIN_BUILD_DIR, SMX_BIN, "run", simulatorScenario(), "--domain", d},
              "/tmp/smx_it_convert_run.log");
    REQUIRE(smx::testing::logShows(run, "all 1 components connected", 60s));
    auto r = smx::testing::runCommand(
        {SMX_BIN, "record", "/fox/points", "/fox/truth", "--no-foxglove", "-o", stem + ".mcap", "--duration", "3", "--domain", d},
        60s);
    INFO(r.out << "\n" << run.log());
    REQUIRE(r.exitCode == 0);
    run.signal(SIGINT);
    REQUIRE(run.wait(10s));

    auto c = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", stem + "_fox.mcap", "--foxglove"}, 60s);
    INFO(c.out);
    REQUIRE(c.exitCode == 0);
    CHECK(c.out.find("/fox/points (smx::msg::PointCloud): its Foxglove view on /fox/points/foxglove (foxglove::PointCloud)") !=
          std::string::npos);
    smx::mcap::FileSummary in, out;
    const Messages a = messagesOf(stem + ".mcap", &in), b = messagesOf(stem + "_fox.mcap", &out);
    CHECK(out.channels.size() == in.channels.size() + 2);
    CHECK(out.schemas.size() == in.schemas.size() + 1); // foxglove::PointCloud, once
    for (const auto& [topic, msgs] : a) {
        INFO(topic);
        REQUIRE(b.count(topic));
        CHECK(b.at(topic) == msgs); // copied byte for byte, every sequence number
        CHECK(b.at(topic + "/foxglove").size() == msgs.size());
    }
    CHECK(!std::ifstream(stem + "_fox.mcap.partial"));

    // Errors: exit 2 and the file with what is wrong; nothing written.
    auto missing = smx::testing::runCommand({SMX_BIN, "convert", stem + "_none.mcap", "-o", stem + "_x.mcap", "--foxglove"});
    CHECK(missing.exitCode == 2);
    CHECK(missing.out.find(stem + "_none.mcap: no such file") != std::string::npos);
    std::ofstream(stem + "_text.mcap") << "not an MCAP file, just some text to be long enough for the reader's size check";
    auto notMcap = smx::testing::runCommand({SMX_BIN, "convert", stem + "_text.mcap", "-o", stem + "_x.mcap", "--foxglove"});
    CHECK(notMcap.exitCode == 2);
    CHECK(notMcap.out.find(stem + "_text.mcap: offset 0: not an MCAP file") != std::string::npos);
    auto exists = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", stem + "_fox.mcap", "--foxglove"});
    CHECK(exists.exitCode == 2);
    CHECK(exists.out.find(stem + "_fox.mcap: exists; --force to overwrite it") != std::string::npos);
    auto same = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", stem + ".mcap", "--foxglove", "--force"});
    CHECK(same.exitCode == 2);
    CHECK(same.out.find("the output is the input") != std::string::npos);
    auto what = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", stem + "_y.mcap"});
    CHECK(what.exitCode == 2);
    CHECK(what.out.find("name the conversion: --foxglove") != std::string::npos);
    auto dir = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", "/nonexistent/out.mcap", "--foxglove"});
    CHECK(dir.exitCode == 1);
    CHECK(dir.out.find("/nonexistent/out.mcap.partial: cannot create the file") != std::string::npos);
    CHECK(!std::ifstream(stem + "_x.mcap"));
    CHECK(!std::ifstream(stem + "_y.mcap"));
    // --force overwrites; the output is then the same as before.
    auto force = smx::testing::runCommand({SMX_BIN, "convert", stem + ".mcap", "-o", stem + "_fox.mcap", "--foxglove", "--force"}, 60s);
    CHECK(force.exitCode == 0);
    CHECK(messagesOf(stem + "_fox.mcap") == b);
    for (const char* f : {".mcap", "_fox.mcap", "_text.mcap"}) std::remove((stem + f).c_str());
}
