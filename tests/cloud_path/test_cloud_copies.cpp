// The copies a cloud takes from the simulator's renderer to the verifier's analysis (issue 28 item 5),
// counted: scenarios/lccp_push_verification.yaml's four components, each in its own host (its own
// DDS participant, as its own process would have) in this process, run until the verifier is done;
// then one more push from here, so that one cloud goes out after every reader's first 2 s (a reader
// whose zero-copy companion matched less than 2 s ago is sent each cloud serialized too:
// OutputPort::kFreshCompanion). Every copy of a cloud's points is counted by smx::countCloudCopy with
// the cloud's stamp, so one cloud's copies can be followed from the render to the verifier.
#include <smx/dds.h>
#include <smx/host.h>
#include <smx/plugin.h>
#include <smx/ports.h>
#include <smx/status_watcher.h>

#include <smx/msg/types.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr const char* kPoints = "/cc/camera/points";
constexpr const char* kPush = "/cc/robot/push";

std::string metric(const smx::msg::ComponentStatus& s, const std::string& key)
{
    for (const auto& kv : s.metrics())
        if (kv.key() == key) return kv.value();
    return "";
}

std::vector<std::string> sorted(std::vector<std::string> v)
{
    std::sort(v.begin(), v.end());
    return v;
}

bool matched(eprosima::fastdds::dds::DataWriter* w)
{
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count >= 1;
}

// The main scenario's wiring and properties, on topics of its own, one process per component.
std::string writeScenario(const std::string& name, const fs::path& out)
{
    const std::string path = (fs::temp_directory_path() / (name + ".yaml")).string();
    std::ofstream(path) << "scenario: " << name << "\n"
                        << "components:\n"
                        << "  - name: simulator\n"
                        << "    type: TabletopSimulator\n"
                        << "    process: simulator\n"
                        << "    properties: {scene: \"" << SMX_SCENES_DIR << "/two_boxes.yaml\", seed: 1}\n"
                        << "    inputs: {push: " << kPush << "}\n"
                        << "    outputs: {cloud: " << kPoints << ", ground_truth: /cc/camera/ground_truth, "
                        << "hand: /cc/robot/hand, push_result: /cc/robot/push_result}\n"
                        << "  - name: segmenter\n"
                        << "    type: LccpSegmenter\n"
                        << "    process: segmenter\n"
                        << "    properties: {preset: P1, remove_ground_plane: true}\n"
                        << "    inputs: {cloud: " << kPoints << "}\n"
                        << "    outputs: {labels: /cc/lccp/labels, segments: /cc/lccp/segments}\n"
                        << "  - name: verifier\n"
                        << "    type: PushVerifier\n"
                        << "    process: verifier\n"
                        << "    inputs: {cloud: " << kPoints << ", labels: /cc/lccp/labels, "
                        << "push_result: /cc/robot/push_result}\n"
                        << "    outputs: {push: " << kPush << ", hypotheses: /cc/push/hypotheses, "
                        << "verified: /cc/push/verified}\n"
                        << "  - name: evaluator\n"
                        << "    type: SegmentationEvaluator\n"
                        << "    process: evaluator\n"
                        << "    properties: {output_dir: \"" << out.string() << "\"}\n"
                        << "    inputs: {ground_truth: /cc/camera/ground_truth, labels: /cc/lccp/labels, "
                        << "verified: /cc/push/verified}\n";
    return path;
}

// On the way from the renderer to the verifier's analysis: the simulator's own copies, its cloud
// port's, the verifier's cloud port's and the verifier's own (not the segmenter's, which reads the
// same topic).
bool onTheWay(const smx::CloudCopy& c)
{
    const std::string host = smx::dds::kHostParticipantPrefix;
    return c.topic == kPoints &&
           (c.where.rfind("simulator: ", 0) == 0 || c.where.rfind(host + "simulator, output 'cloud': ", 0) == 0 ||
            c.where.rfind(host + "verifier, input 'cloud': ", 0) == 0 || c.where.rfind("verifier: ", 0) == 0);
}

// The serialized copy a cloud also takes to a reader in its first 2 s (or to one without companion).
bool serialized(const smx::CloudCopy& c)
{
    return c.where.find("serialized") != std::string::npos || c.where.find("loan -> message") != std::string::npos;
}

struct CloudWay
{
    std::vector<std::string> copies;  // where, in order
    bool serializedToo = false;
    size_t onZeroCopyPath() const { return copies.size(); }
};

struct FlowRun
{
    std::map<int64_t, CloudWay> clouds;  // by stamp: the clouds the verifier received
    int64_t extraStamp = 0;              // the cloud after the push sent from here
    nlohmann::json pushes;               // the evaluator's scores of the verified object
};

// The main flow with $SMX_CLOUD_VIEWS = `views`, then one more push from here.
FlowRun runFlow(const std::string& views, const std::string& tag)
{
    REQUIRE(smx::loadPluginFiles({SMX_SIMULATOR_PLUGIN, SMX_LCCP_PLUGIN, SMX_PUSH_VERIFIER_PLUGIN,
                                  SMX_EVALUATOR_PLUGIN})
                .empty());
    setenv("SMX_CLOUD_VIEWS", views.c_str(), 1);
    setenv("SMX_ZERO_COPY", "on", 1);
    const std::string name = "cloud_copies_" + tag + "_" + std::to_string(getpid());
    const fs::path out = fs::temp_directory_path() / name;
    fs::remove_all(out);
    const std::string file = writeScenario(name, out);
    const smx::Scenario scenario = smx::loadScenario(file, smx::Registry::instance());
    const int domain = 150 + static_cast<int>(getpid() % 50);
    smx::resetCloudCopies();

    FlowRun run;
    smx::dds::Participant side(domain);
    smx::StatusWatcher watcher(side);
    // Of this run's component (the predicates of waitFor get the statuses: it holds the watcher's lock).
    auto statusIn = [&](const smx::StatusWatcher::Statuses& all,
                        const std::string& component) -> std::optional<smx::msg::ComponentStatus> {
        auto it = all.find(component);
        if (it == all.end() || it->second.scenario() != scenario.name) return std::nullopt;
        return it->second;
    };
    {
        std::vector<std::unique_ptr<smx::Host>> hosts;
        for (const char* p : {"evaluator", "verifier", "segmenter", "simulator"}) {
            hosts.push_back(std::make_unique<smx::Host>(scenario, p, domain));
            hosts.back()->start();
        }
        REQUIRE(watcher.waitFor(
            [&](const smx::StatusWatcher::Statuses& all) {
                auto v = statusIn(all, "verifier");
                return v && metric(*v, "done") == "true";
            },
            90s));
        auto v = statusIn(watcher.latest(), "verifier");
        REQUIRE(v);
        CHECK(metric(*v, "pushes") == "3");
        const int before = std::stoi(metric(*v, "clouds"));

        // One more cloud, 2.5 s after the last reader matched: a push into empty table (it moves nothing).
        std::this_thread::sleep_for(2500ms);
        auto* w = side.createWriter(kPush, smx::msg::typeOf<smx::msg::PushCommand>());
        for (int i = 0; i < 1000 && !matched(w); ++i) std::this_thread::sleep_for(10ms);
        REQUIRE(matched(w));
        smx::msg::PushCommand c;
        c.header().frame_id("world");
        c.contact_point().x(0.5);
        c.contact_point().y(0.35);
        c.contact_point().z(0.02);
        c.direction().x(1.0);
        c.distance(0.01);
        c.speed(0.1);
        REQUIRE(w->write(&c));
        REQUIRE(watcher.waitFor(
            [&](const smx::StatusWatcher::Statuses& all) {
                auto s = statusIn(all, "verifier");
                return s && std::stoi(metric(*s, "clouds")) > before;
            },
            20s));
        side.deleteWriter(w);
        for (auto it = hosts.rbegin(); it != hosts.rend(); ++it) (*it)->stop();
    }
    for (const smx::CloudCopy& c : smx::cloudCopies()) {
        if (!onTheWay(c)) continue;
        CloudWay& way = run.clouds[c.stamp];
        way.copies.push_back(c.where);
        way.serializedToo = way.serializedToo || serialized(c);
    }
    // Sorted: a port counts its copy once its write returned, maybe after the reader's copy.
    for (auto& [stamp, way] : run.clouds) std::sort(way.copies.begin(), way.copies.end());
    // Only the clouds the verifier received (the simulator's copies of others have no verifier copy).
    for (auto it = run.clouds.begin(); it != run.clouds.end();) {
        bool received = false;
        for (const std::string& w : it->second.copies) received = received || w.rfind("verifier: ", 0) == 0;
        it = received ? std::next(it) : run.clouds.erase(it);
    }
    if (!run.clouds.empty()) run.extraStamp = run.clouds.rbegin()->first;
    std::ifstream in(out / "report.json");
    if (in) run.pushes = nlohmann::json::parse(in)["pushes"];
    std::cout << "SMX_CLOUD_VIEWS=" << views << ": the copies of each cloud the verifier received, render to "
              << "its analysis\n";
    for (const auto& [stamp, way] : run.clouds) {
        std::cout << "  cloud " << stamp << (stamp == run.extraStamp ? " (the extra push's)" : "") << ": "
                  << way.copies.size() << " copies" << (way.serializedToo ? " (also sent serialized)" : "") << "\n";
        for (const std::string& w : way.copies) std::cout << "    " << w << "\n";
    }
    fs::remove_all(out);
    unlink(file.c_str());
    return run;
}

}  // namespace

TEST_CASE("the main flow copies a cloud at most twice from the render to the verifier's analysis (views), five "
          "times on the copying path, with the same results")
{
    const FlowRun views = runFlow("on", "views");
    const FlowRun copies = runFlow("off", "copies");

    // The verifier received the first cloud, one per push and the extra one.
    REQUIRE(views.clouds.size() >= 5);
    REQUIRE(copies.clouds.size() >= 5);

    // The extra cloud went out after every reader's first 2 s: only the zero-copy path.
    const CloudWay& v = views.clouds.at(views.extraStamp);
    CHECK_FALSE(v.serializedToo);
    CHECK(v.copies.size() <= 2);
    CHECK(v.copies == sorted({"simulator: render -> loan", "verifier: view -> RgbdCloud"}));
    // Every cloud: at most 2 copies but for those also sent serialized to a reader in its first 2 s
    // (then the loan is copied into a message, serialized and deserialized besides: 3 more).
    for (const auto& [stamp, way] : views.clouds) {
        INFO("cloud " << stamp);
        CHECK(way.copies.size() <= (way.serializedToo ? 5u : 2u));
    }

    // The copying path, as before: the same count fails the assertion above.
    const CloudWay& c = copies.clouds.at(copies.extraStamp);
    CHECK_FALSE(c.serializedToo);
    const std::string host = smx::dds::kHostParticipantPrefix;
    CHECK(c.copies == sorted({"simulator: render -> message", host + "simulator, output 'cloud': message -> shared sample",
                              host + "verifier, input 'cloud': shared sample -> message", "verifier: message -> queue",
                              "verifier: message -> RgbdCloud"}));
    CHECK_FALSE(c.copies.size() <= 2);

    // The same verified object after each push either way.
    REQUIRE(views.pushes.is_array());
    CHECK(views.pushes.size() == 3);
    CHECK(views.pushes == copies.pushes);
}
