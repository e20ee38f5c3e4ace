// The `smx` command on bad and good input, as a user runs it.
#include "process.h"

#include <catch2/catch.hpp>

#include <dirent.h>
#include <regex>
#include <set>

using smx::testing::runCommand;

namespace {

std::vector<std::string> badFixtures()
{
    std::vector<std::string> files;
    DIR* d = opendir(SMX_TEST_DATA);
    while (dirent* e = d ? readdir(d) : nullptr) {
        std::string n = e->d_name;
        if (n.rfind("bad_", 0) == 0 && n.size() > 5 && n.substr(n.size() - 5) == ".yaml") files.push_back(n);
    }
    if (d) closedir(d);
    return files;
}

}  // namespace

TEST_CASE("every bad-input fixture gives a one-line error with file and line, and exit status 2")
{
    auto files = badFixtures();
    REQUIRE(files.size() >= 14);
    for (const std::string& f : files) {
        auto r = runCommand({SMX_BIN, "validate", SMX_TEST_DATA "/" + f});
        INFO(f << ": " << r.out);
        CHECK(r.exitCode == 2);
        // One line: "<file>:<line>:<column>: <key>: <message>"; the file may be an include of f.
        CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
        CHECK(std::regex_search(r.out, std::regex(R"(^\S+\.yaml:[0-9]+:[0-9]+: )")));
    }
}

TEST_CASE("smx run on a bad scenario starts nothing and exits 2")
{
    auto r = runCommand({SMX_BIN, "run", SMX_TEST_DATA "/bad_out_of_range.yaml"});
    INFO(r.out);
    CHECK(r.exitCode == 2);
    CHECK(std::regex_search(r.out, std::regex(R"(^\S+/bad_out_of_range\.yaml:5:27: components\[0\]\.properties\.rate_hz: )")));
    CHECK(r.out.find("started host") == std::string::npos);
}

TEST_CASE("smx run and smx host with an SMX_ZERO_COPY they cannot read start nothing and exit 2")
{
    for (const char* command : {"run", "host"}) {
        std::vector<std::string> args = {"/usr/bin/env", "SMX_ZERO_COPY=maybe", SMX_BIN, command,
                                         SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml"};
        if (std::string(command) == "host") {
            args.back() = "--scenario";
            args.insert(args.end(), {SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml", "--process", "ticker"});
        }
        auto r = runCommand(args);
        INFO(command << ": " << r.out);
        CHECK(r.exitCode == 2);
        CHECK(r.out.find(std::string("smx ") + command +
                         ": SMX_ZERO_COPY='maybe': expected on or off (also 1/0, true/false, yes/no)") !=
              std::string::npos);
        CHECK(r.out.find("started host") == std::string::npos);
    }
}

TEST_CASE("smx validate accepts the example scenario")
{
    auto r = runCommand({SMX_BIN, "validate", SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml"});
    INFO(r.out);
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("ok: scenario 'ticker_relay', 3 components in 3 processes") != std::string::npos);
}

TEST_CASE("smx component describe prints ports, properties and a snippet, unknown types list the known ones")
{
    auto r = runCommand({SMX_BIN, "component", "describe", "Ticker"});
    CHECK(r.exitCode == 0);
    CHECK(r.out.find("rate_hz (double, default 10, unit Hz") != std::string::npos);
    CHECK(r.out.find("- name: ticker\n  type: Ticker") != std::string::npos);
    auto bad = runCommand({SMX_BIN, "component", "describe", "Tickr"});
    CHECK(bad.exitCode == 2);
    CHECK(bad.out.find("unknown component type 'Tickr' (known: ") != std::string::npos);
    for (const char* known : {"Relay", "Sink", "Ticker"}) CHECK(bad.out.find(known) != std::string::npos);
}

TEST_CASE("smx with bad arguments exits 2")
{
    CHECK(runCommand({SMX_BIN, "run"}).exitCode == 2);
    CHECK(runCommand({SMX_BIN, "frobnicate"}).exitCode == 2);
}

TEST_CASE("overrides given with --set are validated like the file values")
{
    const std::string file = SMX_SOURCE_SCENARIOS "/examples/ticker_relay.yaml";
    auto ok = runCommand({SMX_BIN, "validate", file, "--set", "ticker.rate_hz=50"});
    CHECK(ok.exitCode == 0);
    auto bad = runCommand({SMX_BIN, "validate", file, "--set", "ticker.rate_hz=-1"});
    INFO(bad.out);
    CHECK(bad.exitCode == 2);
    CHECK(bad.out.find("command line") == 0);
    CHECK(bad.out.find("--set ticker.rate_hz=-1") != std::string::npos);
    auto unknown = runCommand({SMX_BIN, "validate", file, "--set", "tikcer.rate_hz=5"});
    CHECK(unknown.exitCode == 2);
}
