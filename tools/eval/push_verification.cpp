// smx_eval push-verification: for every scene x seed, the loop of scenarios/lccp_push_verification.yaml
// run in-process on the algorithm libraries (deterministic, no DDS):
//   TabletopSimulator (World + Renderer) -> LccpSegmenter (P1, ground plane removed)
//   -> VerificationSession (push, re-render, analyse; up to N verified pushes) ; SegmentationEvaluator measures.
#include "push_verification.h"

#include "common.h"

#include <smx/evaluator/measures.h>
#include <smx/evaluator/report.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/push_verifier/session.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace smx::eval {
namespace {

namespace sim = smx::simulator;
namespace ev = smx::evaluator;
// LCCP segments that lie mostly on ground-truth object `object` (the paper's Fig. 1 count).
int segmentsOnObject(const ev::Labels& gt, const std::vector<uint32_t>& seg, uint32_t object)
{
    std::map<uint32_t, std::pair<size_t, size_t>> count; // label -> (on object, total)
    for (size_t i = 0; i < seg.size(); ++i) {
        if (seg[i] == 0) continue;
        auto& c = count[seg[i]];
        ++c.second;
        if (gt[i] == object) ++c.first;
    }
    int n = 0;
    for (const auto& [label, c] : count) {
        if (2 * c.first > c.second) ++n;
    }
    return n;
}

std::string fixedMm(double m)
{
    return std::to_string(int(std::lround(m * 1000.0)));
}
std::string fixedDeg(double rad)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f", rad * 180.0 / M_PI);
    return buf;
}

struct PushScore
{
    int k = 0; // verified pushes so far
    ev::VerificationScores scores;
    uint32_t hypothesis = 0;
};

struct Run
{
    std::string scene;
    std::string file;
    uint64_t seed = 0;
    ev::SegmentationScores seg;
    size_t segments = 0;
    int segmentsOnObject1 = -1;
    size_t hypotheses = 0;
    int pushesMade = 0;
    int verifiedPushes = 0;
    std::vector<PushScore> afterPush; // one per verified push, k = 1..
    std::vector<std::string> steps;   // a line per push
    double renderMs = 0, lccpMs = 0;
    std::vector<double> renderAfterMs, simulateMs, analysisMs;
    double totalMs = 0;
};

Run runOne(const sim::Scene& scene, const std::string& file, uint64_t seed, int maxPushes,
           lccp::Implementation implementation, const ev::ReportWriter* pictures)
{
    const auto tRun = Clock::now();
    Run run;
    run.scene = scene.name;
    run.file = file;
    run.seed = seed;

    // TabletopSimulator: world settled, default camera and Kinect-like noise seeded by the run's seed.
    sim::World world(scene);
    world.settle(5.0);
    sim::Renderer renderer(sim::Camera(), sim::seededNoise(seed));

    auto t0 = Clock::now();
    sim::RenderedCloud frame = renderer.render(world);
    run.renderMs = msSince(t0);

    // LccpSegmenter: preset P1, ground-plane removal on (as in the scenario).
    lccp::LccpParams lp = lccp::LccpParams::preset(lccp::Preset::P1);
    lp.remove_ground_plane = true;
    lp.implementation = implementation;
    t0 = Clock::now();
    const lccp::LccpResult lr = lccp::LccpSegmenter(lp).segment(sim::toPcl(frame));
    run.lccpMs = msSince(t0);

    // SegmentationEvaluator: missing-depth pixels are background.
    const ev::Labels gt = ev::withoutInvalidPoints(frame.labels, frame.xyz);
    run.seg = ev::evaluateSegmentation(gt, lr.labels);
    run.segments = run.seg.segment_count;
    if (scene.name == "l_shape" || scene.name == "step") run.segmentsOnObject1 = segmentsOnObject(gt, lr.labels, 1);
    const std::string picturePrefix = scene.name + "_s" + std::to_string(seed) + "_";
    if (pictures) {
        pictures->writeImage(picturePrefix + "input.png", ev::colourImage(frame.width, frame.height, frame.rgb));
        pictures->writeImage(picturePrefix + "truth.png", ev::labelImage(frame.width, frame.height, gt));
        pictures->writeImage(picturePrefix + "lccp.png", ev::labelImage(frame.width, frame.height, lr.labels));
    }

    // PushVerifier: the plugin's defaults (the session's own, session.h), but the pushes asked for.
    push_verifier::SessionParams sp;
    sp.maxPushes = maxPushes;
    push_verifier::VerificationSession session(sp);
    std::optional<push_verifier::PushPlan> plan = session.start(perception::rgbdCopy(frame), lr.labels);
    run.hypotheses = session.hypotheses().size();
    if (!plan) run.steps.push_back("no hypothesis eligible for a push");

    while (plan) {
        // TabletopSimulator::onPush: contact and direction in the camera frame -> world.
        sim::PushParams pp =
            sim::pushInWorld(renderer.camera().pose, plan->contact.cast<double>(), plan->direction.cast<double>());
        pp.distance = plan->distance;
        pp.speed = plan->speed;
        pp.pusherRadius = 0.01;
        pp.settleLimit = 5.0;
        const std::map<uint32_t, sim::Pose> posesBefore = world.poses();
        t0 = Clock::now();
        const sim::PushOutcome o = world.push(pp);
        run.simulateMs.push_back(msSince(t0));
        t0 = Clock::now();
        frame = renderer.render(world);
        run.renderAfterMs.push_back(msSince(t0));

        std::optional<push_verifier::PushPlan> next;
        t0 = Clock::now();
        const push_verifier::StepReport s = session.afterPush(perception::rgbdCopy(frame), next);
        run.analysisMs.push_back(msSince(t0));

        if (pictures) {
            // The change between the clouds, on the cloud after the push: changed where something
            // appeared (green), changed where something left (red), unchanged (dark input colours).
            const push_verifier::ChangeResult& c = session.lastChange();
            cv::Mat img = ev::colourImage(frame.width, frame.height, frame.rgb) * 0.3;
            for (size_t i = 0; i < c.changedAfter.size(); ++i) {
                if (!c.changedAfter[i]) continue;
                const bool appeared = i < c.appearedAfter.size() && c.appearedAfter[i];
                img.at<cv::Vec3b>(int(i / frame.width), int(i % frame.width)) =
                    appeared ? cv::Vec3b(0, 200, 0) : cv::Vec3b(0, 0, 200);
            }
            pictures->writeImage(picturePrefix + "push" + std::to_string(s.push) + "_change.png", img);
        }
        std::ostringstream line;
        line << "push " << s.push << ": touched " << o.touched.size() << " object(s), " << s.changedPoints
             << " points changed; ";
        if (s.verified) {
            const ev::Labels gtNow = ev::withoutInvalidPoints(frame.labels, frame.xyz);
            PushScore ps;
            ps.k = session.verifiedPushes();
            ps.hypothesis = s.hypothesis;
            if (const push_verifier::Hypothesis* t = session.tracked()) {
                ps.scores = ev::evaluateVerifiedObject(gtNow, t->points);
                if (pictures) {
                    pictures->writeImage(picturePrefix + "push" + std::to_string(ps.k) + ".png",
                                         ev::verifiedOverlay(frame.width, frame.height, frame.rgb, gtNow, t->points,
                                                             ps.scores.matched_gt_label));
                }
            }
            run.afterPush.push_back(ps);
            line << "hypothesis " << s.hypothesis << " verified (" << s.verifiedPoints << " confirmed, " << s.candidatePoints << " candidates), coverage "
                 << ps.scores.coverage << ", fp " << ps.scores.false_positive_ratio;
            // The estimated motion against the matched object's true one, both in the camera frame.
            const uint32_t id = ps.scores.matched_gt_label;
            if (id != 0 && posesBefore.count(id)) {
                const Eigen::Isometry3d camInv = renderer.camera().pose.inverse();
                const Eigen::Isometry3d truth =
                    camInv * world.pose(id).isometry() * posesBefore.at(id).isometry().inverse() * renderer.camera().pose;
                const Eigen::Isometry3d est = s.motion.cast<double>();
                const Eigen::Vector3d origin = camInv * posesBefore.at(id).position; // the object's frame, camera frame
                const Eigen::Isometry3d err = truth.inverse() * est;
                line << "; motion error " << fixedMm((est * origin - truth * origin).norm())
                     << " mm at the object's frame origin, " << fixedDeg(Eigen::AngleAxisd(err.rotation()).angle())
                     << " deg (true rotation "
                     << fixedDeg(Eigen::AngleAxisd(truth.rotation()).angle()) << " deg)";
            }
        } else {
            line << s.reason;
        }
        run.steps.push_back(line.str());
        plan = next;
    }
    run.pushesMade = session.pushes();
    run.verifiedPushes = session.verifiedPushes();
    run.totalMs = msSince(tRun);
    return run;
}

double mean(const std::vector<double>& v)
{
    if (v.empty()) return 0;
    double s = 0;
    for (double x : v) s += x;
    return s / double(v.size());
}

struct Mean
{
    std::vector<double> wov, fp, fn, fos, fus, segments, onObject;
    std::vector<std::vector<double>> coverage, falsePositives; // [k-1]
    explicit Mean(int pushes) : coverage(size_t(pushes)), falsePositives(size_t(pushes)) {}
    void add(const Run& r)
    {
        wov.push_back(r.seg.wov);
        fp.push_back(r.seg.fp);
        fn.push_back(r.seg.fn);
        fos.push_back(r.seg.f_os);
        fus.push_back(r.seg.f_us);
        segments.push_back(double(r.segments));
        if (r.segmentsOnObject1 >= 0) onObject.push_back(r.segmentsOnObject1);
        for (const PushScore& p : r.afterPush) {
            if (p.k < 1 || size_t(p.k) > coverage.size()) continue;
            coverage[size_t(p.k) - 1].push_back(p.scores.coverage);
            falsePositives[size_t(p.k) - 1].push_back(p.scores.false_positive_ratio);
        }
    }
};

std::string fixed(double v, int digits = 3)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

nlohmann::json meanJson(const Mean& m)
{
    nlohmann::json j;
    j["runs"] = m.wov.size();
    j["wov"] = mean(m.wov);
    j["fp"] = mean(m.fp);
    j["fn"] = mean(m.fn);
    j["f_os"] = mean(m.fos);
    j["f_us"] = mean(m.fus);
    j["segments"] = mean(m.segments);
    if (!m.onObject.empty()) j["segments_on_object"] = mean(m.onObject);
    j["after_push"] = nlohmann::json::array();
    for (size_t k = 0; k < m.coverage.size(); ++k) {
        nlohmann::json p;
        p["pushes"] = k + 1;
        p["runs"] = m.coverage[k].size();
        p["coverage"] = m.coverage[k].empty() ? nlohmann::json(nullptr) : nlohmann::json(mean(m.coverage[k]));
        p["false_positive_ratio"] =
            m.falsePositives[k].empty() ? nlohmann::json(nullptr) : nlohmann::json(mean(m.falsePositives[k]));
        j["after_push"].push_back(p);
    }
    return j;
}

} // namespace

int runPushVerification(const PushVerificationOptions& o)
{
    const std::optional<LoadedScenes> loaded = loadScenes(o.scenes, PushVerificationOptions{}.scenes);
    if (!loaded) return kBadInput;
    const std::vector<sim::Scene>& scenes = loaded->scenes;
    const std::vector<std::string>& files = loaded->files;
    lccp::Implementation implementation = lccp::Implementation::Pcl;
    try {
        implementation = lccp::parseImplementation(o.lccp_implementation);
    } catch (const std::exception& e) {
        std::cerr << "smx eval: error: --lccp-implementation: " << e.what() << "\n";
        return kBadInput;
    }

    std::optional<ev::ReportWriter> pictures;
    try {
        if (o.pictures) pictures.emplace(o.out);
    } catch (const std::exception& e) {
        std::cerr << "smx eval: error: " << e.what() << "\n";
        return kFailure;
    }
    const bool tty = ::isatty(2) != 0;
    const size_t total = scenes.size() * size_t(o.seeds);
    std::vector<Run> runs;
    const auto tAll = Clock::now();
    size_t done = 0;
    for (size_t s = 0; s < scenes.size(); ++s) {
        for (int seed = 1; seed <= o.seeds; ++seed) {
            progress(tty, done, total, scenes[s].name + " seed " + std::to_string(seed));
            try {
                runs.push_back(runOne(scenes[s], files[s], uint64_t(seed), o.pushes, implementation,
                                      pictures ? &*pictures : nullptr));
            } catch (const std::exception& e) {
                if (tty) std::fprintf(stderr, "\n");
                std::cerr << "smx eval: error: scene " << files[s] << " seed " << seed << ": " << e.what() << "\n";
                return kFailure;
            }
            ++done;
        }
    }
    progress(tty, done, total, "done");
    const double totalSeconds = msSince(tAll) / 1000.0;

    // Per scene means, in file order.
    std::vector<std::pair<std::string, Mean>> perScene;
    Mean all(o.pushes);
    for (const Run& r : runs) {
        auto it = std::find_if(perScene.begin(), perScene.end(), [&](const auto& p) { return p.first == r.scene; });
        if (it == perScene.end()) {
            perScene.emplace_back(r.scene, Mean(o.pushes));
            it = perScene.end() - 1;
        }
        it->second.add(r);
        all.add(r);
    }

    auto cell = [](const std::vector<double>& v) { return v.empty() ? std::string("    -") : fixed(mean(v)); };
    std::printf("push verification: %zu scenes x %d seeds, LCCP P1 with ground-plane removal (%s supervoxels), up "
                "to %d verified pushes\n\n",
                scenes.size(), o.seeds, lccp::implementationName(implementation), o.pushes);
    std::printf("%-14s %6s %6s %6s %6s %6s %6s", "scene", "WOv", "fp", "fn", "F_os", "F_us", "segs");
    for (int k = 1; k <= o.pushes; ++k) std::printf("  cov%d   fp%d", k, k);
    std::printf("\n");
    for (const auto& [name, m] : perScene) {
        std::printf("%-14s %6s %6s %6s %6s %6s %6s", name.c_str(), fixed(mean(m.wov)).c_str(),
                    fixed(mean(m.fp)).c_str(), fixed(mean(m.fn)).c_str(), fixed(mean(m.fos)).c_str(),
                    fixed(mean(m.fus)).c_str(), fixed(mean(m.segments), 1).c_str());
        for (size_t k = 0; k < size_t(o.pushes); ++k)
            std::printf(" %5s  %5s", cell(m.coverage[k]).c_str(), cell(m.falsePositives[k]).c_str());
        std::printf("\n");
    }
    std::printf("\n");
    for (const auto& [name, m] : perScene) {
        if (m.onObject.empty()) continue;
        std::printf("Fig. 1: %s: LCCP segments on the object per seed:", name.c_str());
        for (double v : m.onObject) std::printf(" %d", int(v));
        std::printf(" (paper: %s)\n", name == "step" ? "2" : "1");
    }
    std::printf("\nmean WOv %.3f over %zu runs\n", mean(all.wov), all.wov.size());
    for (size_t k = 0; k < size_t(o.pushes); ++k) {
        if (all.coverage[k].empty()) {
            std::printf("after push %zu: no run reached it\n", k + 1);
            continue;
        }
        std::printf("after push %zu: coverage %.3f, false positives %.3f (%zu of %zu runs)\n", k + 1,
                    mean(all.coverage[k]), mean(all.falsePositives[k]), all.coverage[k].size(), runs.size());
    }
    std::vector<double> render, lccpMs, simulate, analysis;
    for (const Run& r : runs) {
        render.push_back(r.renderMs);
        render.insert(render.end(), r.renderAfterMs.begin(), r.renderAfterMs.end());
        lccpMs.push_back(r.lccpMs);
        simulate.insert(simulate.end(), r.simulateMs.begin(), r.simulateMs.end());
        analysis.insert(analysis.end(), r.analysisMs.begin(), r.analysisMs.end());
    }
    std::printf("timing (median ms): render %.1f, LCCP %.1f, push simulation %.1f, push analysis %.1f; total %.1f s\n",
                median(render), median(lccpMs), median(simulate), median(analysis), totalSeconds);

    // The same as JSON.
    nlohmann::json j;
    j["seeds"] = o.seeds;
    j["scenes_glob"] = o.scenes;
    j["max_verified_pushes"] = o.pushes;
    j["lccp"] = {{"preset", "P1"},
                 {"remove_ground_plane", true},
                 {"implementation", lccp::implementationName(implementation)}};
    j["scenes"] = nlohmann::json::array();
    for (const auto& [name, m] : perScene) {
        nlohmann::json s = meanJson(m);
        s["scene"] = name;
        j["scenes"].push_back(s);
    }
    j["runs"] = nlohmann::json::array();
    for (const Run& r : runs) {
        nlohmann::json jr;
        jr["scene"] = r.scene;
        jr["file"] = r.file;
        jr["seed"] = r.seed;
        jr["segmentation"] = ev::toJson(r.seg);
        if (r.segmentsOnObject1 >= 0) jr["segments_on_object"] = r.segmentsOnObject1;
        jr["hypotheses"] = r.hypotheses;
        jr["pushes_made"] = r.pushesMade;
        jr["verified_pushes"] = r.verifiedPushes;
        jr["after_push"] = nlohmann::json::array();
        for (const PushScore& p : r.afterPush) {
            nlohmann::json jp = ev::toJson(p.scores);
            jp["pushes"] = p.k;
            jp["hypothesis"] = p.hypothesis;
            jr["after_push"].push_back(jp);
        }
        jr["steps"] = r.steps;
        jr["ms"] = {{"render", r.renderMs},         {"lccp", r.lccpMs},       {"render_after_push", r.renderAfterMs},
                    {"push_simulation", r.simulateMs}, {"push_analysis", r.analysisMs}, {"total", r.totalMs}};
        j["runs"].push_back(jr);
    }
    nlohmann::json summary = meanJson(all);
    summary["mean_wov"] = mean(all.wov);
    summary["median_ms"] = {{"render", median(render)},
                            {"lccp", median(lccpMs)},
                            {"push_simulation", median(simulate)},
                            {"push_analysis", median(analysis)}};
    summary["total_seconds"] = totalSeconds;
    j["summary"] = summary;
    try {
        const ev::ReportWriter writer(o.out);
        const auto path = writer.writeJson("report.json", j);
        std::printf("report: %s\n", path.string().c_str());
    } catch (const std::exception& e) {
        std::cerr << "smx eval: error: " << e.what() << "\n";
        return kFailure;
    }
    return kOk;
}

} // namespace smx::eval
