// The client API (smx/client.h, smx/any_topic.h, smx/control.h) through in-process participants on
// one domain: discovery, typed and any-type readers and writers, serialization, the control protocol.
#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/control.h>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include "../support/eventually.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

using namespace std::chrono_literals;
using smx::test::eventually;

namespace {

int testDomain() { return 60 + static_cast<int>(getpid() % 9); }

smx::msg::LogRecord record(uint64_t seq, const std::string& text)
{
    smx::msg::LogRecord r;
    r.header().source("test");
    r.header().seq(seq);
    r.header().stamp_ns(smx::msg::nowNs());
    r.message(text);
    return r;
}

}  // namespace

TEST_CASE("client: discovery reports a writer's topic and type and its participant by name")
{
    smx::ClientOptions named;
    named.name = "smx test writer side";
    smx::Client writerSide(testDomain(), named);
    smx::Client watcher(testDomain(), smx::ClientOptions::withDiscovery());
    smx::Writer<smx::msg::LogRecord> w(writerSide, "/test/client/discovered");

    const auto type = watcher.discovery().writerType("/test/client/discovered", 10s);
    REQUIRE(type);
    CHECK(*type == smx::msg::typeOf<smx::msg::LogRecord>().name);
    CHECK(watcher.discovery().topic("/test/client/discovered").writers.size() == 1);
    CHECK(eventually([&] {
        for (const auto& [guid, name] : watcher.discovery().participants())
            if (name == "smx test writer side") return true;
        return false;
    }));
    CHECK(smx::Discovery::companion("smx/zc/camera/points"));
    CHECK_FALSE(smx::Discovery::companion("/camera/points"));

    smx::Client plain(testDomain());
    CHECK_THROWS_AS(plain.discovery(), std::logic_error);
}

TEST_CASE("client: a typed writer reaches a typed and an any-type reader that count matches and acknowledgements")
{
    smx::Client a(testDomain()), b(testDomain());
    std::mutex m;
    std::vector<std::string> typed, any;
    std::atomic<int> readerMatched{0};
    smx::Reader<smx::msg::LogRecord> r1(
        b, "/test/client/flow",
        [&](const smx::msg::LogRecord& r) {
            std::lock_guard<std::mutex> lock(m);
            typed.push_back(r.message());
        },
        smx::dds::kReaderProfile, [&](int n) { readerMatched = n; });
    smx::AnyReader r2(b, "/test/client/flow", smx::msg::typeOf<smx::msg::LogRecord>(), [&](const void* s) {
        std::lock_guard<std::mutex> lock(m);
        any.push_back(static_cast<const smx::msg::LogRecord*>(s)->message());
    });
    smx::Writer<smx::msg::LogRecord> w(a, "/test/client/flow");
    REQUIRE(w.waitMatched(2, 10s));
    CHECK(w.matched() == 2);
    REQUIRE(eventually([&] { return readerMatched == 1 && r2.matched() == 1; }));
    for (uint64_t i = 1; i <= 3; ++i) REQUIRE(w.write(record(i, "line " + std::to_string(i))));
    CHECK(w.waitAcknowledged(5s));
    REQUIRE(eventually([&] {
        std::lock_guard<std::mutex> lock(m);
        return typed.size() == 3 && any.size() == 3;
    }));
    CHECK(typed == std::vector<std::string>{"line 1", "line 2", "line 3"});
    CHECK(any == typed);
    CHECK(w.qosSummary().rfind("reliable, ", 0) == 0);

    // EndpointQos in code: Fast DDS's default reader QoS, made reliable.
    smx::EndpointQos q("");
    q.reliable = true;
    q.keepLast = 7;
    smx::AnyReader r3(b, "/test/client/flow", smx::msg::typeOf<smx::msg::LogRecord>(), [](const void*) {}, q);
    CHECK(r3.qosSummary() == "reliable, keep last 7");
}

TEST_CASE("client: Serializer round trip and bytes that are not the type are refused")
{
    const auto& type = smx::msg::typeOf<smx::msg::LogRecord>();
    const smx::Serializer ser(type);
    const smx::msg::LogRecord in = record(42, "serialized");
    const std::vector<uint8_t> cdr = ser.serialize(&in);
    REQUIRE(!cdr.empty());
    CHECK(ser.size(&in) >= cdr.size());
    size_t visited = 0;
    CHECK(ser.serialize(&in, [&](const uint8_t*, size_t n) { visited = n; }));
    CHECK(visited == cdr.size());
    smx::msg::LogRecord out;
    REQUIRE(ser.deserialize(cdr.data(), cdr.size(), &out));
    CHECK(out.header().seq() == 42);
    CHECK(out.message() == "serialized");
    const std::vector<uint8_t> junk = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f};
    CHECK_FALSE(ser.deserialize(junk.data(), junk.size(), &out));
}

TEST_CASE("control: a server carries out each request once and answers repeats alike and ignores others' targets")
{
    smx::Client serverSide(testDomain()), clientSide(testDomain());
    std::atomic<int> handled{0};
    smx::ControlServer server(serverSide, "test-server", [&](const smx::msg::Control& c, smx::msg::ControlReply& r) {
        if (c.target() != "test/one") return false;
        ++handled;
        r.ok(c.command() == "ping");
        r.message(c.command() == "ping" ? "pong" : "unknown command '" + c.command() + "'");
        return true;
    });
    smx::ControlClient client(clientSide);

    smx::msg::Control c;
    c.target("test/one");
    c.command("ping");
    const auto reply = client.request(c, 10);
    REQUIRE(reply);
    CHECK(reply->ok());
    CHECK(reply->message() == "pong");
    CHECK(reply->target() == "test/one");
    CHECK(reply->header().source() == "test-server");
    CHECK(handled == 1);

    c.command("jump");
    const auto refused = client.request(c, 10);
    REQUIRE(refused);
    CHECK_FALSE(refused->ok());
    CHECK(refused->message() == "unknown command 'jump'");

    c.target("test/other");
    CHECK_FALSE(client.request(c, 1.0));  // nobody's: sent again every 0.3 s, never answered
    CHECK(handled == 2);

    // A repeat of one request (same source and seq, as clients send until answered) is carried out once.
    smx::Writer<smx::msg::Control> raw(clientSide, smx::dds::kControlTopic);
    std::atomic<int> replies{0};
    smx::Reader<smx::msg::ControlReply> watch(clientSide, smx::dds::kControlReplyTopic,
                                               [&](const smx::msg::ControlReply& r) {
                                                   if (r.request_source() == "repeater") ++replies;
                                               });
    REQUIRE(raw.waitMatched(1, 10s));
    REQUIRE(eventually([&] { return watch.matched() >= 1; }));
    smx::msg::Control rep;
    rep.target("test/one");
    rep.command("ping");
    rep.header().source("repeater");
    rep.header().seq(7);
    for (int i = 0; i < 3; ++i) {
        raw.write(rep);
        std::this_thread::sleep_for(50ms);
    }
    REQUIRE(eventually([&] { return replies == 3; }));
    CHECK(handled == 3);
}

TEST_CASE("control: a long-running request is carried out once while the client repeats it and answered when done")
{
    smx::Client serverSide(testDomain()), clientSide(testDomain());
    std::atomic<int> handled{0};
    smx::ControlServer server(
        serverSide, "slow-server",
        [&](const smx::msg::Control& req, smx::msg::ControlReply& r) {
            // Only its own target: the other control test may run on the same domain (testDomain()).
            if (req.target() != "host/slow") return false;
            ++handled;
            std::this_thread::sleep_for(1000ms);  // the client repeats meanwhile (every 0.3 s)
            r.ok(true);
            r.message("done");
            return true;
        },
        [](const smx::msg::Control& c) { return c.command() == "slow"; });
    smx::msg::Control c;
    c.target("host/slow");
    c.command("slow");
    const auto reply = smx::controlRequest(clientSide, c, 10);
    REQUIRE(reply);
    CHECK(reply->ok());
    CHECK(reply->message() == "done");
    CHECK(handled == 1);  // the repeats during it were neither carried out nor answered
}
