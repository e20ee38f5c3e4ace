// `smx run` with real host processes over real Fast DDS, observed through smx/monitor/status.
#include "process.h"

#include <smx/dds.h>
#include <smx/status_watcher.h>

#include <smx/msg/summary.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <set>
#include <sys/wait.h>
#include <thread>

using namespace std::chrono_literals;
using smx::StatusWatcher;
using smx::testing::Child;

namespace {

const std::string kData = SMX_TEST_DATA "/integration/";

std::string metric(const smx::msg::ComponentStatus& s, const std::string& key)
{
    for (const auto& kv : s.metrics()) {
        if (kv.key() == key) return kv.value();
    }
    return "";
}

long metricInt(const StatusWatcher::Statuses& all, const std::string& component, const std::string& key)
{
    auto it = all.find(component);
    if (it == all.end()) return -1;
    std::string v = metric(it->second, key);
    return v.empty() ? -1 : std::stol(v);
}

bool inState(const StatusWatcher::Statuses& all, const std::string& component, const std::string& state)
{
    auto it = all.find(component);
    return it != all.end() && it->second.state() == state;
}

// `smx run <scenario>` on its own domain, with the test plugins on the path.
struct Run
{
    Run(const std::string& scenario, const std::string& name)
        : domain(smx::testing::testDomain(name)), participant(domain), watcher(participant),
          child({SMX_BIN, "run", kData + scenario, "--domain", std::to_string(domain)},
                "/tmp/smx_it_" + name + ".log")
    {
    }
    // Stops it like Ctrl-C does; returns the exit code (-1 if it did not exit).
    int interrupt() { return child.interrupt(10s).value_or(-1); }

    int domain;
    smx::dds::Participant participant;
    StatusWatcher watcher;
    Child child;
};

struct PluginPath
{
    PluginPath() { setenv("SMX_PLUGIN_PATH", SMX_TEST_PLUGIN_DIR, 1); }
};
const PluginPath pluginPath;

}  // namespace

TEST_CASE("ticker -> relay -> sink across three processes delivers 1000 messages at 100 Hz, none lost, in order")
{
    Run run("chain_1000.yaml", "chain_1000");
    bool done = run.watcher.waitFor(
        [](const auto& all) {
            return metricInt(all, "sink", "received") >= 1000 && metricInt(all, "ticker", "sent") >= 1000;
        },
        60s);
    auto all = run.watcher.latest();
    INFO(run.child.log());
    std::string statuses;
    for (const auto& [name, st] : all) statuses += smx::msg::summarize(st, true) + "\n";
    INFO(statuses << "sink received " << metricInt(all, "sink", "received") << ", lost " << metricInt(all, "sink", "lost"));
    REQUIRE(done);
    CHECK(metricInt(all, "sink", "received") == 1000);
    CHECK(metricInt(all, "sink", "lost") == 0);
    CHECK(metricInt(all, "sink", "out_of_order") == 0);
    CHECK(metricInt(all, "sink", "last_seq") == 1000);
    CHECK(metricInt(all, "ticker", "sent") == 1000);
    std::set<int32_t> pids;
    for (const auto& [name, s] : all) pids.insert(s.pid());
    CHECK(pids.size() == 3);
    CHECK(run.interrupt() == 0);
    CHECK(run.child.log().find("stopped in") != std::string::npos);
}

TEST_CASE("end_when_done: the run ends by itself, exit 0, once the slow relay has passed every message on")
{
    // The ticker is done after 0.3 s; the relay needs 3 s for its 300 messages: without the drain the
    // hosts would stop with most of them still queued, and the sink would not log its 300.
    const int domain = smx::testing::testDomain("chain_ends");
    Child child({SMX_BIN, "run", kData + "chain_ends.yaml", "--domain", std::to_string(domain)},
                "/tmp/smx_it_chain_ends.log");
    const auto code = child.exitCode(60s);
    INFO(child.log());
    REQUIRE(code);
    CHECK(*code == 0);
    const std::string log = child.log();
    CHECK(log.find("ends by itself once ticker is done") != std::string::npos);
    CHECK(log.find("ticker done after") != std::string::npos);
    CHECK(log.find("the flow drained in") != std::string::npos);
    CHECK(log.find("[sink] received 300 messages: 0 lost, 0 out of order") != std::string::npos);
    CHECK(log.find("stopped in") != std::string::npos);
}

TEST_CASE("end_when_done with --keep-running: the run goes on after the ticker is done, until Ctrl-C")
{
    const int domain = smx::testing::testDomain("chain_keeps");
    smx::dds::Participant participant(domain);
    StatusWatcher watcher(participant);
    Child child({SMX_BIN, "run", kData + "chain_ends.yaml", "--domain", std::to_string(domain), "--keep-running"},
                "/tmp/smx_it_chain_keeps.log");
    REQUIRE(watcher.waitFor([](const auto& all) { return metricInt(all, "sink", "received") == 300; }, 60s));
    // Done (and drained) 2 s ago at the latest: a run that ends by itself would have exited by now.
    std::this_thread::sleep_for(2s);
    INFO(child.log());
    CHECK(child.log().find("the flow drained") == std::string::npos);
    CHECK(child.log().find("stopped in") == std::string::npos);
    CHECK(child.interrupt(15s) == 0);
}

TEST_CASE("scenarios/lccp_osd.yaml: three real mOSD scenes segmented and scored, then it ends by itself, exit 0")
{
    // data/osd/: learn0, learn20, learn40 with their labels; the evaluator's report has a frame per
    // scene, each scored for the objects and the parts ground truth.
    for (const char* scene : {"learn0.pcd", "learn20.pcd", "learn40.pcd"}) {
        INFO("the scenario's data: " << SMX_SOURCE_DIR "/data/osd/" << scene);
        REQUIRE(std::filesystem::is_regular_file(std::string(SMX_SOURCE_DIR "/data/osd/") + scene));
    }
    const std::string out = "/tmp/smx_it_lccp_osd";
    std::filesystem::remove_all(out);
    const int domain = smx::testing::testDomain("lccp_osd");
    Child child({"/usr/bin/env", "--chdir=" SMX_SOURCE_DIR, SMX_BIN, "run", "scenarios/lccp_osd.yaml", "--domain",
                 std::to_string(domain), "--set", "evaluator.output_dir=" + out},
                "/tmp/smx_it_lccp_osd.log");
    const auto code = child.exitCode(120s);
    INFO(child.log());
    REQUIRE(code);
    CHECK(*code == 0);
    CHECK(child.log().find("dataset done after") != std::string::npos);
    CHECK(child.log().find("the flow drained in") != std::string::npos);
    std::ifstream in(out + "/report.json");
    REQUIRE(in);
    nlohmann::json report;
    in >> report;
    CHECK(report["ground_truth_labels"] == "osd");
    const nlohmann::json& frames = report["frames"];
    REQUIRE(frames.size() == 3);
    std::set<std::string> scenes;
    for (const nlohmann::json& f : frames) {
        scenes.insert(f["frame"].get<std::string>());
        INFO(f["frame"] << ": objects WOv " << f["objects"]["wov"] << ", parts WOv " << f["parts"]["wov"]);
        // LCCP P1, beta 10 deg finds these table-top objects (measured 0.95-0.98): a broken segmenter,
        // pairing or ground truth mapping falls far below.
        CHECK(f["objects"]["wov"].get<double>() >= 0.9);
        CHECK(f["objects"]["gt_region_count"].get<int>() >= 2);
        CHECK(f["parts"]["wov"].get<double>() >= 0.85);
        CHECK(std::filesystem::is_regular_file(out + "/segments_" + f["frame"].get<std::string>() + ".png"));
    }
    CHECK(scenes == std::set<std::string>{"learn0", "learn20", "learn40"});
}

TEST_CASE("kill -9 of the relay's host is seen, the host restarted, and the flow resumes")
{
    Run run("restart.yaml", "restart");
    REQUIRE(run.watcher.waitFor(
        [](const auto& all) { return metricInt(all, "sink", "received") > 50 && inState(all, "relay", "connected"); },
        30s));
    const int32_t oldPid = run.watcher.latest().at("relay").pid();
    REQUIRE(oldPid > 0);
    kill(oldPid, SIGKILL);
    bool restarted = run.watcher.waitFor(
        [oldPid](const auto& all) {
            auto it = all.find("relay");
            return it != all.end() && it->second.pid() != oldPid && it->second.state() == "connected";
        },
        30s);
    INFO(run.child.log());
    REQUIRE(restarted);
    const long before = metricInt(run.watcher.latest(), "sink", "received");
    CHECK(run.watcher.waitFor([before](const auto& all) { return metricInt(all, "sink", "received") > before + 100; },
                              30s));
    const std::string log = run.child.log();
    CHECK(log.find("host 'relay' (pid " + std::to_string(oldPid) + ") killed by signal 9") != std::string::npos);
    CHECK(log.find("restarting in 0.5 s (restart 1)") != std::string::npos);
    CHECK(run.interrupt() == 0);
}

TEST_CASE("a component that throws in onConnect goes to failed while the others keep running")
{
    Run run("thrower.yaml", "thrower");
    REQUIRE(run.watcher.waitFor([](const auto& all) { return inState(all, "thrower", "failed"); }, 30s));
    auto all = run.watcher.latest();
    CHECK(all.at("thrower").last_error() == "onConnect: thrown in onConnect");
    const long before = metricInt(all, "sink", "received");
    // The sink shares the thrower's process and goes on receiving.
    CHECK(run.watcher.waitFor([before](const auto& a) { return metricInt(a, "sink", "received") > before + 100; }, 30s));
    all = run.watcher.latest();
    CHECK(inState(all, "sink", "connected"));
    CHECK(inState(all, "ticker", "connected"));
    CHECK(all.at("sink").pid() == all.at("thrower").pid());
    CHECK(smx::testing::alive(all.at("thrower").pid()));
    CHECK(run.interrupt() == 0);
}

TEST_CASE("the example scenario: smx topic hz from another process shows the configured rate and no drops")
{
    smx::testing::ExampleRun example("example");
    Child& run = example.run;
    // The last report: a full window at the ticker's 100 Hz.
    const std::string last = example.lastReport("hz");
    INFO(last);
    double rate = std::stod(last.substr(last.find("rate ") + 5));
    CHECK(rate == Approx(100.0).margin(10.0));
    CHECK(last.find(" 0 dropped (0 total)") != std::string::npos);
    CHECK(run.interrupt(10s) == 0);
}
