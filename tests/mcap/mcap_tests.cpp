// MCAP writer and reader (mcap.dev/spec): round trips, the byte layout of the fixed parts, and bad files.
#include <smx/mcap.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <csignal>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace smx::mcap;

namespace {

std::string tempFile(const std::string& name)
{
    return "/tmp/smx_mcap_test_" + std::to_string(::getpid()) + "_" + name + ".mcap";
}

std::string contents(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(f), {});
}

void overwrite(const std::string& path, const std::string& bytes)
{
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(bytes.data(), std::streamsize(bytes.size()));
}

uint64_t le64(const std::string& s, size_t at)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t(uint8_t(s[at + i])) << (8 * i);
    return v;
}

// Two channels of one schema; 1000 messages of growing size, small chunks so that there are many.
std::string writeSample(const std::string& name, uint64_t chunkSize = 4096)
{
    const std::string path = tempFile(name);
    WriterOptions o;
    o.chunkSize = chunkSize;
    Writer w(path, o);
    const uint16_t s = w.addSchema("smx::msg::Payload", "omgidl", "struct Payload { sequence<octet> data; };");
    const uint16_t a = w.addChannel(s, "/a", "cdr", {{"type", "smx::msg::Payload"}});
    const uint16_t b = w.addChannel(s, "/b", "cdr");
    for (uint32_t i = 0; i < 1000; ++i) {
        std::vector<uint8_t> data(i % 97, uint8_t(i));
        w.write(i % 3 == 0 ? b : a, i, 1000 + i, 900 + i, data.data(), data.size());
    }
    w.close();
    return path;
}

} // namespace

TEST_CASE("a written file reads back: every message in order, channels, schema and statistics")
{
    const std::string path = writeSample("roundtrip");
    std::vector<Message> got;
    std::vector<std::string> topics;
    const FileSummary s = read(path, [&](const Channel& c, const Message& m) {
        got.push_back(m);
        topics.push_back(c.topic);
    });
    REQUIRE(got.size() == 1000);
    for (uint32_t i = 0; i < 1000; ++i) {
        CHECK(got[i].sequence == i);
        CHECK(got[i].logTime == 1000 + i);
        CHECK(got[i].publishTime == 900 + i);
        CHECK(got[i].data == std::vector<uint8_t>(i % 97, uint8_t(i)));
        CHECK(topics[i] == (i % 3 == 0 ? "/b" : "/a"));
    }
    CHECK(s.library == "smx");
    REQUIRE(s.schemas.size() == 1);
    CHECK(s.schemas.at(1).encoding == "omgidl");
    CHECK(s.channels.at(0).metadata.at("type") == "smx::msg::Payload");
    REQUIRE(s.hasStatistics);
    CHECK(s.statistics.messageCount == 1000);
    CHECK(s.statistics.channelMessageCounts.at(0) == 666);
    CHECK(s.statistics.channelMessageCounts.at(1) == 334);
    CHECK(s.statistics.chunkCount > 5);
    CHECK(s.statistics.messageStartTime == 1000);
    CHECK(s.statistics.messageEndTime == 1999);
    std::remove(path.c_str());
}

TEST_CASE("the fixed parts are where the specification puts them")
{
    const std::string path = writeSample("layout");
    const std::string f = contents(path);
    const std::string magic("\x89MCAP0\r\n", 8);
    CHECK(f.substr(0, 8) == magic);
    CHECK(f.substr(f.size() - 8) == magic);
    CHECK(uint8_t(f[8]) == 0x01); // Header first
    // Footer: opcode 0x02, length 20, summary_start, summary_offset_start, summary_crc; then the magic.
    const size_t footer = f.size() - 8 - 29;
    CHECK(uint8_t(f[footer]) == 0x02);
    CHECK(le64(f, footer + 1) == 20);
    const uint64_t summaryStart = le64(f, footer + 9), summaryOffsetStart = le64(f, footer + 17);
    REQUIRE(summaryStart > 0);
    REQUIRE(summaryOffsetStart > summaryStart);
    CHECK(uint8_t(f[summaryStart]) == 0x03); // the summary's first group: schemas
    // The record before the summary is Data End (opcode 0x0F, 4 bytes).
    CHECK(uint8_t(f[summaryStart - 13]) == 0x0F);
    CHECK(le64(f, summaryStart - 12) == 4);
    // Summary offsets: one per group (schemas, channels, statistics, chunk indexes), each 17 bytes.
    CHECK(footer - summaryOffsetStart == 4 * (9 + 17));
    for (size_t k = 0; k < 4; ++k) CHECK(uint8_t(f[summaryOffsetStart + k * 26]) == 0x0E);
    std::remove(path.c_str());
}

TEST_CASE("an empty recording is a valid file")
{
    const std::string path = tempFile("empty");
    {
        Writer w(path);
    }
    const FileSummary s = read(path);
    CHECK(s.messages == 0);
    CHECK(s.statistics.messageCount == 0);
    std::remove(path.c_str());
}

TEST_CASE("bad files are refused with the file and the offset of the problem")
{
    const std::string path = writeSample("bad");
    const std::string good = contents(path);

    SECTION("not an MCAP file")
    {
        overwrite(path, std::string(100, 'x'));
        CHECK_THROWS_WITH(read(path), Catch::Contains(path) && Catch::Contains("offset 0: not an MCAP file"));
    }
    SECTION("truncated")
    {
        overwrite(path, good.substr(0, good.size() / 2));
        CHECK_THROWS_WITH(read(path), Catch::Contains("no trailing magic (file truncated?)"));
    }
    SECTION("a flipped byte inside a chunk")
    {
        std::string bad = good;
        const size_t chunk = bad.find('\x06', 8 + 9 + 9); // after magic and header: the first chunk opcode is later
        REQUIRE(chunk != std::string::npos);
        bad[bad.size() / 3] = char(bad[bad.size() / 3] ^ 0x55);
        overwrite(path, bad);
        CHECK_THROWS_WITH(read(path), Catch::Contains(path) && Catch::Contains("offset"));
    }
    SECTION("a missing file")
    {
        CHECK_THROWS_WITH(read("/nonexistent/x.mcap"), Catch::Contains("/nonexistent/x.mcap: cannot open"));
    }
    SECTION("a file that cannot be created")
    {
        CHECK_THROWS_WITH(Writer("/nonexistent/dir/x.mcap"), Catch::Contains("/nonexistent/dir/x.mcap: cannot create"));
    }
    std::remove(path.c_str());
}

TEST_CASE("a write that fails (file size limit, as a full disk) leaves a file that reads up to its last whole chunk")
{
    const std::string path = tempFile("full");
    // In a child: its file size limit is the full disk; write() then fails with EFBIG (SIGXFSZ ignored).
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit limit{60000, 60000};
        setrlimit(RLIMIT_FSIZE, &limit);
        int code = 1;
        try {
            WriterOptions o;
            o.chunkSize = 4096;
            Writer w(path, o);
            const uint16_t s = w.addSchema("smx::msg::Payload", "omgidl", "struct Payload { sequence<octet> data; };");
            const uint16_t c = w.addChannel(s, "/a", "cdr");
            std::vector<uint8_t> data(500, 7);
            try {
                for (uint32_t i = 0; i < 100000; ++i) w.write(c, i + 1, 1000 + i, 1000 + i, data.data(), data.size());
            } catch (const McapError& e) {
                const std::string what = e.what();
                if (what.find("write failed at offset") == std::string::npos || what.find("too large") == std::string::npos)
                    _exit(3);
                code = int(w.salvage() % 200);  // the messages kept, for the parent to compare
                if (!w.failed()) _exit(4);
            }
        } catch (...) {
            _exit(5);
        }
        _exit(code);
    }
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    const int kept = WEXITSTATUS(status);
    REQUIRE(kept > 5);  // 3, 4, 5: the child's own failures
    uint64_t n = 0;
    const FileSummary s = read(path, [&](const Channel& ch, const Message& m) {
        CHECK(ch.topic == "/a");
        CHECK(m.sequence == ++n);  // every message up to the cut, in order
    });
    CHECK(int(n % 200) == kept);
    CHECK(n > 50);
    CHECK(contents(path).size() <= 60000);
    CHECK_FALSE(s.hasStatistics);  // no summary section: it ends at the Data End and Footer
    std::remove(path.c_str());
}
