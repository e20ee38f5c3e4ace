// `smx test` itself: a bad script is refused before anything runs, and a failing step fails the
// run and shows in the JUnit XML (so the scripts in tests/integration/*.yaml can fail).
#include "process.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using smx::testing::runCommand;
namespace fs = std::filesystem;

namespace {

// A fresh directory with `text` as script.yaml; returns the directory.
std::string writeScript(const std::string& name, const std::string& text)
{
    const fs::path dir = fs::temp_directory_path() / ("smx_it_script_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "script.yaml") << text;
    return dir.string();
}

// `smx test` on a script of `text` in a fresh directory, removed afterwards.
smx::testing::Result runScript(const std::string& name, const std::string& text)
{
    const std::string dir = writeScript(name, text);
    auto r = runCommand({SMX_BIN, "test", dir + "/script.yaml"});
    fs::remove_all(dir);
    return r;
}

}  // namespace

TEST_CASE("smx test: a bad script names file, line, column and key, exits 2 and launches nothing")
{
    const std::string dir = writeScript("bad", "name: bad\n"
                                               "steps:\n"
                                               "  - launch: {scenario: " SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml}\n"
                                               "  - wait: {component: ticker, colour: blue}\n");
    const auto r = runCommand({SMX_BIN, "test", dir + "/script.yaml", "--junit", dir + "/out.xml"});
    INFO(r.out);
    CHECK(r.exitCode == 2);
    CHECK(r.out.find(dir + "/script.yaml:4:") != std::string::npos);
    CHECK(r.out.find("steps[1].wait.colour: unknown option") != std::string::npos);
    CHECK(r.out.find("launch") == std::string::npos); // nothing ran: no step lines
    CHECK_FALSE(fs::exists(dir + "/out.xml"));

    const auto u = runScript("bad_step", "steps:\n  - luanch: {scenario: x.yaml}\n");
    CHECK(u.exitCode == 2);
    CHECK(u.out.find("script.yaml:2:5: steps[0]: unknown step 'luanch'") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("smx test: a failing expectation exits 1, says why, and the JUnit XML has the failure")
{
    const std::string dir = writeScript("fail", "name: failing\n"
                                                "steps:\n"
                                                "  - run: {command: [true]}\n"
                                                "  - expect: {topic: /nobody/publishes, type: Payload, count: {ge: 1}, within: 0.5}\n"
                                                "  - run: {command: [true]}\n");
    const auto r = runCommand({SMX_BIN, "test", dir + "/script.yaml", "--junit", dir + "/out.xml"});
    INFO(r.out);
    CHECK(r.exitCode == 1);
    CHECK(r.out.find("\u2713 1 run true") != std::string::npos);
    CHECK(r.out.find("\u2717 2 expect /nobody/publishes count ge 1") != std::string::npos);
    CHECK(r.out.find("count = 0, expected ge 1") != std::string::npos);
    CHECK(r.out.find("3 steps, 1 passed, 1 failed, 1 not run") != std::string::npos);
    const std::string xml = smx::testing::readFile(dir + "/out.xml");
    INFO(xml);
    CHECK(xml.find("<testsuite name=\"failing\" tests=\"3\" failures=\"1\"") != std::string::npos);
    CHECK(xml.find("<failure message=\"count = 0, expected ge 1") != std::string::npos);
    CHECK(xml.find("<skipped") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("smx test: a watch's every holds for the messages that meet its where, not for the others")
{
    const auto script = [](const std::string& second) {
        return "name: where_every\n"
               "steps:\n"
               "  - watch: {topic: /it/labels, as: firsts, type: SecLabel, where: {label: 1}, every: {models: {ge: 1}}}\n"
               "  - publish: {topic: /it/labels, type: SecLabel, data: {label: 2, models: 0}}\n"
               "  - publish: {topic: /it/labels, type: SecLabel, data: {label: 1, models: " +
               second +
               "}}\n"
               "  - expect: {watch: firsts, count: {eq: 1}, within: 5}\n";
    };
    // label 2 with models 0 is not one of the watched messages: it does not fail every.
    const auto r = runScript("where_every_ok", script("3"));
    INFO(r.out);
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("4 steps, 4 passed, 0 failed") != std::string::npos);
    // A watched message against every fails the expectation and is named.
    const auto f = runScript("where_every_bad", script("0"));
    INFO(f.out);
    CHECK(f.exitCode == 1);
    CHECK(f.out.find("models = 0, expected ge 1") != std::string::npos);
}
