// The SegmentationEvaluator plugin in an in-process host, fed over DDS from another participant.
#include "../support/eventually.h"

#include <smx/dds.h>
#include <smx/host.h>
#include <smx/plugin.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>

#include <smx/msg/types.h>

#include <nlohmann/json.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <optional>
#include <thread>
#include <unistd.h>

using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

using smx::test::eventually;

std::string writeScenario(const fs::path& outDir, const std::string& tag)
{
    const std::string path = "/tmp/smx_evaluator_" + tag + "_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << "scenario: evaluator_test\n"
                           "components:\n"
                           "  - name: eval\n"
                           "    type: SegmentationEvaluator\n"
                           "    process: p\n"
                           "    properties: {output_dir: \""
                        << outDir.string()
                        << "\"}\n"
                           "    inputs: {ground_truth: /evt/gt, labels: /evt/labels, verified: /evt/verified}\n";
    return path;
}

nlohmann::json readReport(const fs::path& file)
{
    std::ifstream in(file);
    nlohmann::json j = nlohmann::json::object();
    if (!in) return j;
    try {
        j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception&) {
    }
    return j.is_object() ? j : nlohmann::json::object();
}

smx::msg::LabeledPointCloud cloud(std::vector<uint32_t> labels, uint64_t seq)
{
    smx::msg::LabeledPointCloud c;
    c.header().seq(seq);
    c.width(2);
    c.height(2);
    c.xyz(std::vector<float>(12, 1.0f));
    c.rgb(std::vector<uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255});
    c.labels(std::move(labels));
    return c;
}

bool matched(eprosima::fastdds::dds::DataWriter* w)
{
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    w->get_publication_matched_status(st);
    return st.current_count >= 1;
}

// An evaluator in an in-process host and, once connect() is called, a participant writing its three inputs.
struct EvaluatorRun
{
    EvaluatorRun(const std::string& tag, int domainOffset)
        : out(fs::temp_directory_path() / ("smx_evaluator_" + tag + "_" + std::to_string(getpid()))),
          file((fs::remove_all(out), writeScenario(out, tag))), scenario(smx::loadScenario(file, smx::Registry::instance())),
          domain(110 + static_cast<int>((getpid() + domainOffset) % 9)), host(scenario, "p", domain)
    {
        host.start();
    }
    ~EvaluatorRun()
    {
        host.stop();
        for (auto* w : {gtW, labelsW, verifiedW})
            if (w) side->deleteWriter(w);
        fs::remove_all(out);
        unlink(file.c_str());
    }
    void connect()
    {
        side.emplace(domain);
        gtW = side->createWriter("/evt/gt", smx::msg::typeOf<smx::msg::LabeledPointCloud>());
        labelsW = side->createWriter("/evt/labels", smx::msg::typeOf<smx::msg::LabeledPointCloud>());
        verifiedW = side->createWriter("/evt/verified", smx::msg::typeOf<smx::msg::VerifiedObject>());
        REQUIRE(eventually([&] { return matched(gtW) && matched(labelsW) && matched(verifiedW); }));
        REQUIRE(eventually([&] { return host.state("eval") == smx::State::Connected; }));
    }

    const fs::path out;
    const std::string file;
    const smx::Scenario scenario;
    const int domain;
    smx::Host host;
    std::optional<smx::dds::Participant> side;
    eprosima::fastdds::dds::DataWriter *gtW = nullptr, *labelsW = nullptr, *verifiedW = nullptr;
};

} // namespace

TEST_CASE("plugin: scores segments and the verified object, writes report.json and pictures")
{
    REQUIRE(smx::loadPluginFiles({SMX_EVALUATOR_PLUGIN}).empty());
    EvaluatorRun run("plugin", 0);
    const fs::path& out = run.out;
    REQUIRE(run.host.state("eval") == smx::State::Initialized);
    CHECK(fs::is_directory(out));
    run.connect();
    auto &host = run.host;
    auto *gtW = run.gtW, *labelsW = run.labelsW, *verifiedW = run.verifiedW;

    // Ground truth: background, object 1 (2 points), object 2; segments match it exactly.
    auto gt = cloud({0, 1, 1, 2}, 1);
    auto labels = cloud({5, 3, 3, 4}, 1);
    REQUIRE(gtW->write(&gt));
    REQUIRE(labelsW->write(&labels));
    const fs::path report = out / "report.json";
    REQUIRE(eventually([&] { return readReport(report).value("segmentation", nlohmann::json()).is_object(); }));
    const nlohmann::json seg = readReport(report)["segmentation"];
    CHECK(seg["wov"].get<double>() == Approx(1.0));
    CHECK(seg["f_us"].get<double>() == Approx(0.0));
    CHECK(seg["gt_region_count"] == 2);
    CHECK(fs::exists(out / "input.png"));
    CHECK(fs::exists(out / "segments.png"));
    CHECK(fs::exists(out / "ground_truth.png"));

    // Verified object {1, 2, 3} after 1 push: object 1 fully covered, 1 of 3 points false.
    smx::msg::VerifiedObject v;
    v.object_id(7);
    v.pushes(1);
    v.verified(true);
    v.point_indices(std::vector<uint32_t>{1, 2, 3});
    REQUIRE(verifiedW->write(&v));
    REQUIRE(eventually([&] { return readReport(report).value("pushes", nlohmann::json::array()).size() == 1; }));
    const nlohmann::json push = readReport(report)["pushes"][0];
    CHECK(push["object_id"] == 7);
    CHECK(push["pushes"] == 1);
    CHECK(push["matched_gt_label"] == 1);
    CHECK(push["coverage"].get<double>() == Approx(1.0));
    CHECK(push["false_positive_ratio"].get<double>() == Approx(1.0 / 3.0));
    CHECK(fs::exists(out / "verified_7_push1.png"));
    CHECK(readReport(report)["push_curve"][0]["mean_coverage"].get<double>() == Approx(1.0));

    // An out-of-range index is logged and skipped, not a crash.
    v.pushes(2);
    v.point_indices(std::vector<uint32_t>{1, 99});
    REQUIRE(verifiedW->write(&v));
    std::this_thread::sleep_for(200ms);
    CHECK(host.state("eval") == smx::State::Connected);
    CHECK(readReport(report)["pushes"].size() == 1);
}

TEST_CASE("plugin: labels and verified objects are scored against the ground truth of their stamp, whatever comes first")
{
    REQUIRE(smx::loadPluginFiles({SMX_EVALUATOR_PLUGIN}).empty());
    EvaluatorRun run("pairing", 5);
    run.connect();
    const fs::path& out = run.out;
    auto *gtW = run.gtW, *labelsW = run.labelsW, *verifiedW = run.verifiedW;

    // Two frames whose ground truths differ: in frame A points 1 and 2 are one object, in frame B
    // points 2 and 3 (the object was pushed).
    auto gtA = cloud({0, 1, 1, 2}, 1), gtB = cloud({0, 1, 2, 2}, 2);
    gtA.header().stamp_ns(1000);
    gtB.header().stamp_ns(2000);
    // B's segment labels and A's verified object come first, a second before any ground truth.
    auto labelsB = cloud({0, 4, 3, 3}, 1);
    labelsB.header().stamp_ns(2000);
    smx::msg::VerifiedObject v;
    v.header().stamp_ns(1000);
    v.object_id(3);
    v.pushes(1);
    v.verified(true);
    v.point_indices(std::vector<uint32_t>{1, 2});
    REQUIRE(labelsW->write(&labelsB));
    REQUIRE(verifiedW->write(&v));
    std::this_thread::sleep_for(1s);
    const fs::path report = out / "report.json";
    CHECK(readReport(report).empty());  // nothing scored without its ground truth
    REQUIRE(gtW->write(&gtA));
    REQUIRE(gtW->write(&gtB));
    REQUIRE(eventually([&] {
        const auto j = readReport(report);
        return j.value("segmentation", nlohmann::json()).is_object() && j.value("pushes", nlohmann::json::array()).size() == 1;
    }));
    const nlohmann::json j = readReport(report);
    // Against B the labels are exact; against A (the latest when they came, or the first) they would not be.
    CHECK(j["segmentation"]["wov"].get<double>() == Approx(1.0));
    CHECK(j["ground_truth_seq"] == 2);
    // Against A the verified points are all of object 1; against B they would be half of each.
    CHECK(j["pushes"][0]["matched_gt_label"] == 1);
    CHECK(j["pushes"][0]["coverage"].get<double>() == Approx(1.0));
    CHECK(j["pushes"][0]["false_positive_ratio"].get<double>() == Approx(0.0));
}

TEST_CASE("plugin: an output_dir that cannot be created puts the component in failed")
{
    REQUIRE(smx::loadPluginFiles({SMX_EVALUATOR_PLUGIN}).empty());
    const fs::path blocker = fs::temp_directory_path() / ("smx_evaluator_blocker_" + std::to_string(getpid()));
    fs::remove_all(blocker);
    std::ofstream(blocker) << "a file, not a folder";
    const std::string file = writeScenario(blocker / "out", "bad");
    const smx::Scenario s = smx::loadScenario(file, smx::Registry::instance());
    smx::Host host(s, "p", 110 + static_cast<int>(getpid() % 9));
    host.start();
    CHECK(host.state("eval") == smx::State::Failed);
    host.stop();
    fs::remove(blocker);
    unlink(file.c_str());
}
