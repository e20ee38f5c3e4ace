#include "../support/type_table.h"

#include <smx/manifest.h>
#include <smx/scenario.h>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

using namespace smx;

namespace {

const std::string kData = SMX_TEST_DATA;

// The example plugin's types (Ticker, Relay, Sink) as declared there, plus CloudSink, which only the
// tests have: a PointCloud input and a required property.
class TestCatalog : public test::TypeTable
{
  public:
    TestCatalog()
    {
        add("Ticker", [](ManifestBuilder& b) {
            b.description("Publishes payloads at a fixed rate");
            b.output<msg::Payload>("out");
            b.property("rate_hz", 10.0).unit("Hz").range(0.001, 100000);
            b.property("payload_bytes", 0).unit("bytes").range(0, 100000000);
            b.property("count", 0).description("0 = unlimited").range(0, 1e12);
        });
        add("Relay", [](ManifestBuilder& b) {
            b.input<msg::Payload>("in");
            b.output<msg::Payload>("out");
        });
        add("Sink", [](ManifestBuilder& b) {
            b.input<msg::Payload>("in");
            b.property("expect_count", 0).range(0, 1e12);
        });
        add("CloudSink", [](ManifestBuilder& b) {
            b.input<msg::PointCloud>("in").topic("/clouds");
            b.required<std::string>("frame");
        });
    }
};

const TestCatalog& catalog()
{
    static const TestCatalog c;
    return c;
}

std::string data(const std::string& name) { return kData + "/" + name; }

Scenario load(const std::string& name, const std::vector<std::string>& overrides = {})
{
    return loadScenario(data(name), catalog(), overrides);
}

ConfigError errorOf(const std::string& path, const std::vector<std::string>& overrides = {})
{
    try {
        loadScenario(path, catalog(), overrides);
    } catch (const ConfigError& e) {
        return e;
    }
    FAIL("no ConfigError for " << path);
    return ConfigError({}, "", "");
}

std::string tempFile(const std::string& stem)
{
    std::string name = stem + "_" + std::to_string(getpid()) + ".yaml";
    return (std::filesystem::temp_directory_path() / name).string();
}

// A scenario written to a temporary file, for the smaller cases.
ConfigError errorOfText(const std::string& text)
{
    std::string path = tempFile("smx_test_scenario");
    std::ofstream(path) << text;
    ConfigError e = errorOf(path);
    std::remove(path.c_str());
    return e;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void checkError(const ConfigError& e, const std::string& file, int line, const std::string& key,
                const std::string& fragment)
{
    INFO(e.what());
    CHECK(e.location().file == file);
    CHECK(e.location().line == line);
    CHECK(e.key() == key);
    CHECK(contains(e.message(), fragment));
}

}  // namespace

TEST_CASE("config errors are one line: file, line, column, key, message", "[scenario]")
{
    CHECK(std::string(ConfigError({"a.yaml", 3, 7}, "components[0].type", "bad").what()) ==
          "a.yaml:3:7: components[0].type: bad");
    CHECK(std::string(ConfigError({"a.yaml", 3, 0}, "k", "m").what()) == "a.yaml:3: k: m");
    CHECK(std::string(ConfigError({"a.yaml", 0, 0}, "", "missing").what()) == "a.yaml: missing");
    CHECK(std::string(ConfigError({"command line", 0, 0}, "--set a.b=1", "x\ny").what()) ==
          "command line: --set a.b=1: x y");
    CHECK(toString(RestartPolicy::Never) == "never");
    CHECK(toString(RestartPolicy::OnFailure) == "on-failure");
    CHECK(toString(RestartPolicy::Always) == "always");
}

TEST_CASE("a valid scenario is loaded with its processes and topics", "[scenario]")
{
    Scenario s = load("good_ticker_relay.yaml");
    CHECK(s.name == "ticker_relay");
    CHECK(s.file == data("good_ticker_relay.yaml"));
    CHECK(s.domain == 3);
    REQUIRE(s.components.size() == 3);
    const ComponentConfig& ticker = s.components[0];
    CHECK(ticker.name == "ticker");
    CHECK(ticker.type == "Ticker");
    CHECK(ticker.process == "ticker");
    CHECK(ticker.restart == RestartPolicy::Never);
    CHECK(std::get<double>(ticker.properties.at("rate_hz")) == 100.0);
    CHECK(ticker.outputs.at("out") == "/examples/ticks");
    CHECK(ticker.location.file == data("good_ticker_relay.yaml"));
    CHECK(ticker.location.line == 5);
    CHECK(ticker.location.column == 5);
    const ComponentConfig* relay = s.find("relay");
    REQUIRE(relay);
    CHECK(relay->restart == RestartPolicy::OnFailure);
    CHECK(relay->inputs.at("in") == "/examples/ticks");
    CHECK(relay->outputs.at("out") == "/examples/relayed");
    CHECK(s.find("sink")->restart == RestartPolicy::Always);
    CHECK(std::get<int64_t>(s.find("sink")->properties.at("expect_count")) == 50);
    CHECK(s.find("nobody") == nullptr);
    CHECK(s.processes() == std::vector<std::string>{"ticker", "middle"});
    auto middle = s.componentsIn("middle");
    REQUIRE(middle.size() == 2);
    CHECK(middle[0]->name == "relay");
    CHECK(middle[1]->name == "sink");
    CHECK(s.componentsIn("elsewhere").empty());
}

TEST_CASE("defaults fill every property and port", "[scenario]")
{
    Scenario s = load("good_defaults.yaml");
    CHECK_FALSE(s.domain.has_value());
    const ComponentConfig* ticker = s.find("ticker");
    REQUIRE(ticker);
    CHECK(ticker->process == "ticker");
    CHECK(ticker->properties.size() == 3);
    CHECK(std::get<double>(ticker->properties.at("rate_hz")) == 10.0);
    CHECK(std::get<int64_t>(ticker->properties.at("payload_bytes")) == 0);
    CHECK(std::get<int64_t>(ticker->properties.at("count")) == 0);
    CHECK(ticker->outputs == std::map<std::string, std::string>{{"out", "/ticker/out"}});
    CHECK(ticker->inputs.empty());
    const ComponentConfig* sink = s.find("sink");
    CHECK(sink->inputs == std::map<std::string, std::string>{{"in", "/sink/in"}});
    CHECK(std::get<int64_t>(sink->properties.at("expect_count")) == 0);
    CHECK(s.processes() == std::vector<std::string>{"ticker", "sink"});
}

TEST_CASE("included components come first, at the point of the include", "[scenario]")
{
    Scenario s = load("good_include.yaml");
    CHECK(s.name == "with_include");
    REQUIRE(s.components.size() == 2);
    CHECK(s.components[0].name == "source");
    CHECK(s.components[0].location.file == data("part_source.yaml"));
    CHECK(s.components[0].location.line == 3);
    CHECK(std::get<double>(s.components[0].properties.at("rate_hz")) == 0.5);
    CHECK(s.components[1].name == "sink");
    CHECK(s.components[1].location.file == data("good_include.yaml"));
}

TEST_CASE("includes may be lists and are relative to the including file", "[scenario]")
{
    Scenario s = load("good_include_list.yaml");
    std::vector<std::string> names;
    for (const auto& c : s.components) names.push_back(c.name);
    CHECK(names == std::vector<std::string>{"first", "source", "relayed_sink", "relay"});
    CHECK(s.find("relayed_sink")->location.file == data("include/part_sink.yaml"));
}

TEST_CASE("overrides from the command line", "[scenario]")
{
    Scenario s = load("good_ticker_relay.yaml", {"ticker.rate_hz=0.5", "sink.expect_count=7", "ticker.count=3"});
    CHECK(std::get<double>(s.find("ticker")->properties.at("rate_hz")) == 0.5);
    CHECK(std::get<int64_t>(s.find("sink")->properties.at("expect_count")) == 7);
    CHECK(std::get<int64_t>(s.find("ticker")->properties.at("count")) == 3);

    // A required property can be given on the command line; CloudSink's input has a default topic.
    Scenario r = load("bad_missing_required.yaml", {"cloud.frame=map"});
    CHECK(std::get<std::string>(r.find("cloud")->properties.at("frame")) == "map");
    CHECK(r.find("cloud")->inputs.at("in") == "/clouds");
}

TEST_CASE("bad overrides are errors on the command line", "[scenario]")
{
    const std::string file = data("good_ticker_relay.yaml");
    auto check = [&](const std::string& entry, const std::string& fragment) {
        ConfigError e = errorOf(file, {entry});
        INFO(e.what());
        CHECK(e.location().file == "command line");
        CHECK(e.location().line == 0);
        CHECK(e.key() == "--set " + entry);
        CHECK(contains(e.message(), fragment));
    };
    check("ticker.rate_hz=abc", "expected double, got 'abc'");
    check("ticker.rate_hz=-5", "value -5 is out of range [0.001, 100000] Hz");
    check("ticker.count=1.5", "expected int, got '1.5'");
    check("nobody.rate_hz=1", "unknown component 'nobody' (components: ticker, relay, sink)");
    check("ticker.speed=1", "unknown property 'speed' of Ticker (declared: rate_hz, payload_bytes, count)");
    check("ticker=1", "expected <component>.<property>=<value>");
    check("ticker.rate_hz", "expected <component>.<property>=<value>");
    CHECK(std::string(errorOf(file, {"ticker.rate_hz=abc"}).what()) ==
          "command line: --set ticker.rate_hz=abc: expected double, got 'abc'");
}

TEST_CASE("a file that does not exist", "[scenario]")
{
    ConfigError e = errorOf(data("no_such_scenario.yaml"));
    CHECK(e.location().file == data("no_such_scenario.yaml"));
    CHECK(e.location().line == 0);
    CHECK(e.key() == "");
    CHECK(contains(e.message(), "does not exist"));
}

TEST_CASE("bad scenario files name file, line and key", "[scenario]")
{
    // The error of the data file `name` names it, the line and the key.
    const auto checkBad = [](const std::string& name, int line, const std::string& key, const std::string& message) {
        checkError(errorOf(data(name)), data(name), line, key, message);
    };
    checkBad("bad_yaml_syntax.yaml", 6, "", "YAML syntax error");
    checkBad("bad_unknown_type.yaml", 6, "components[1].type",
             "unknown component type 'Teleporter' (known types: CloudSink, Relay, Sink, Ticker)");
    checkBad("bad_unknown_property.yaml", 7, "components[0].properties.rate",
             "unknown property 'rate' of Ticker (declared: rate_hz, payload_bytes, count)");
    checkBad("bad_wrong_type.yaml", 6, "components[0].properties.rate_hz", "expected double, got 'fast'");
    checkBad("bad_out_of_range.yaml", 5, "components[0].properties.rate_hz",
             "value -5 is out of range [0.001, 100000] Hz");
    checkBad("bad_missing_required.yaml", 6, "components[1].properties.frame",
             "missing required property 'frame' (string) of CloudSink");
    checkBad("bad_unknown_port.yaml", 6, "components[0].inputs.input",
             "unknown input port 'input' of Relay (inputs: in)");
    checkBad("bad_unknown_key.yaml", 5, "components[0].propertes", "unknown key 'propertes'");
    checkBad("bad_unknown_top_key.yaml", 2, "domian",
             "unknown key 'domian' (expected one of: scenario, domain, include, components, hosts, security, "
             "end_when_done)");
    checkBad("bad_topic_name.yaml", 6, "components[0].outputs.out", "topic 'examples/ticks' must start with '/'");
    checkBad("bad_topic_reserved.yaml", 5, "components[0].inputs.in", "is reserved");
    checkBad("bad_qos_profile.yaml", 5, "components[0].qos.in", "no data_reader profile 'smx_writer' in");
    checkBad("bad_qos_port.yaml", 6, "components[0].qos.input", "unknown port 'input' of Relay (ports: in, out)");
    checkBad("bad_security.yaml", 3, "security",
             "expected the directory config/security/smx-security.sh made for this scenario");
    checkBad("bad_deadline.yaml", 5, "components[0].deadline", "seconds a callback may run; 0: no watchdog");
}

TEST_CASE("deadline and qos: the watchdog's limit and a port's QoS profile", "[scenario]")
{
    Scenario s = load("good_deadline_qos.yaml");
    REQUIRE(s.components.size() == 1);
    CHECK(s.components[0].deadline == 0.5);
    CHECK(s.components[0].qos.at("in") == "smx_reader_sensor");
    CHECK(s.components[0].qos.at("out") == "smx_writer_deep");
    Scenario d = load("good_ticker_relay.yaml");
    for (const ComponentConfig& c : d.components) {
        CHECK(c.deadline == ComponentConfig::kDefaultDeadline);
        CHECK(c.qos.empty());
    }
}

TEST_CASE("security: the directory relative to the scenario file, off when absent", "[scenario]")
{
    Scenario s = load("good_security.yaml");
    CHECK(s.security == std::filesystem::path(kData + "/../security_dir").lexically_normal().string());
    CHECK(s.securityAt.line == 3);
    CHECK(load("good_ticker_relay.yaml").security.empty());
}

TEST_CASE("end_when_done: the components whose done ends the run, in the top-level file only", "[scenario]")
{
    Scenario s = load("good_end_when_done.yaml");
    CHECK(s.endWhenDone == std::vector<std::string>{"ticker"});
    CHECK(s.endWhenDoneAt.line == 3);
    CHECK(load("good_ticker_relay.yaml").endWhenDone.empty());
    // An included file's end_when_done is not the including scenario's.
    CHECK(load("good_include_ends.yaml").endWhenDone.empty());
    checkError(errorOf(data("bad_end_when_done.yaml")), data("bad_end_when_done.yaml"), 3, "end_when_done[1]",
               "no component 'tickr' (components: ticker)");
}

TEST_CASE("a topic used with two message types names both uses", "[scenario]")
{
    ConfigError e = errorOf(data("bad_topic_two_types.yaml"));
    checkError(e, data("bad_topic_two_types.yaml"), 10, "components[1].inputs.in",
               "topic /shared is used with two message types");
    CHECK(contains(e.message(), "smx::msg::Payload by ticker.out (" + data("bad_topic_two_types.yaml") + ":6)"));
    CHECK(contains(e.message(), "smx::msg::PointCloud by cloud.in"));
}

TEST_CASE("component names are unique across includes", "[scenario]")
{
    checkError(errorOf(data("bad_duplicate_name.yaml")), data("bad_duplicate_name.yaml"), 6, "components[1].name",
               "duplicate component name 'source' (first defined at " + data("part_source.yaml") + ":3)");
}

TEST_CASE("include errors", "[scenario]")
{
    checkError(errorOf(data("bad_include_missing.yaml")), data("bad_include_missing.yaml"), 2, "include",
               "included file 'no_such_file.yaml' does not exist");
    checkError(errorOf(data("bad_include_self.yaml")), data("bad_include_self.yaml"), 2, "include",
               "'bad_include_self.yaml' includes itself");
    std::string a = data("bad_include_cycle_a.yaml");
    std::string b = data("bad_include_cycle_b.yaml");
    checkError(errorOf(a), b, 3, "include[0]", "include cycle: " + a + " -> " + b + " -> " + a);
}

TEST_CASE("smaller mistakes", "[scenario]")
{
    auto err = [](const std::string& text) { return errorOfText(text); };
    const std::string head = "scenario: s\ncomponents:\n  - name: t\n    type: Ticker\n";
    CHECK(err("components: []\n").key() == "scenario");
    CHECK(err("components: []\n").message() == "missing required key (the scenario's name)");
    CHECK(err("scenario: s\ndomain: 300\n").message() == "value 300 is out of range [0, 232]");
    CHECK(err("scenario: s\ndomain: x\n").message() == "expected int, got 'x'");
    CHECK(err("- a\n- b\n").message().find("expected a map") == 0);
    CHECK(err("scenario: s\ncomponents: {a: 1}\n").message() == "expected a list of components");
    CHECK(err("scenario: s\ncomponents:\n  - type: Ticker\n").message() == "missing required key 'name'");
    CHECK(err("scenario: s\ncomponents:\n  - name: t\n").message() == "missing required key 'type'");
    CHECK(err("scenario: s\ncomponents:\n  - name: a-b\n    type: Ticker\n").key() == "components[0].name");
    CHECK(err(head + "    restart: sometimes\n").message() == "expected one of never, on-failure, always");
    CHECK(err(head + "    process: 'a b'\n").key() == "components[0].process");
    CHECK(err(head + "    outputs: {out: /a//b}\n").message() == "topic '/a//b' contains '//'");
    CHECK(err(head + "    outputs: {out: /a/b/}\n").message() == "topic '/a/b/' must not end with '/'");
    CHECK(err(head + "    outputs: {out: /a-b}\n").message().find("may only contain") != std::string::npos);
    CHECK(err(head + "    outputs: {out: smx/x}\n").message() == "topic 'smx/x' must start with '/'");
    CHECK(err(head + "    outputs: {in: /x}\n").message() == "unknown output port 'in' of Ticker (outputs: out)");
    CHECK(err(head + "    properties: {rate_hz: 1, rate_hz: 2}\n").key() == "components[0].properties.rate_hz");
    ConfigError e = err(head + "    properties:\n      rate_hz:\n");
    CHECK(e.message() == "expected double, got null");
    CHECK(e.location().line == 6);
}

TEST_CASE("the snippet of describeManifest is a valid scenario", "[scenario]")
{
    for (const std::string& type : catalog().types()) {
        if (type == "CloudSink") continue;  // has a required property
        std::string text = describeManifest(*catalog().find(type));
        std::string snippet = text.substr(text.find("- name:"));
        std::string scenario = "scenario: snippet\ncomponents:\n";
        size_t start = 0;
        while (start < snippet.size()) {
            size_t end = snippet.find('\n', start);
            scenario += "  " + snippet.substr(start, end - start) + "\n";
            start = end + 1;
        }
        std::string path = tempFile("smx_test_snippet");
        std::ofstream(path) << scenario;
        INFO(scenario);
        CHECK_NOTHROW(loadScenario(path, catalog()));
        std::remove(path.c_str());
    }
}
