// smx_bench_perception: the three performance targets of the deliverable's data flow (issue 3),
// each against its baseline in the same run.
//
//  1. LCCP: the LccpSegmenter component in its own `smx host` process, fed over DDS, against PCL's
//     SACSegmentation + SupervoxelClustering + LCCPSegmentation called directly here on the same
//     cloud, and against the smx_lccp library call alone (in-process). Target: component <= 1.15x.
//  2. Push analysis: VerificationSession::afterPush (change detection, x-means, ICP motion,
//     verification) on simulated clouds before/after real pushes. Target <= 0.5 s per push; the
//     push paper's 2-5 s is printed as a fixed reference figure.
//  3. Render: simulator::Renderer::render of a VGA cloud, against a Bullet rayTest per pixel and a
//     one-plane floor. Target <= 100 ms.
//  4. Simulator -> verifier, end to end (issue 28 item 5): a VGA cloud from the TabletopSimulator's
//     render to the PushVerifier's RgbdCloud, each component in its own `smx host`, on the copying
//     path ($SMX_CLOUD_VIEWS=off: message, shared sample, message, queue, RgbdCloud) and by view
//     (loan, RgbdCloud), both pairs running side by side, their clouds interleaved. Target: lower.
// Then one PASS/MISS line per target. Exit status 0 unless the benchmark itself could not run.
#include "bench_process.h"
#include "lccp_component_client.h"
#include "lccp_conversions.h"
#include "lccp_direct.h"
#include "render_baselines.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/executor.h>
#include <smx/status_watcher.h>
#include <smx/msg/types.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/push_verifier/session.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <glob.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

namespace smx::bench {
namespace {

namespace fs = std::filesystem;
namespace sim = smx::simulator;

struct Options
{
    int samples = 30;
    int warmup = 10;
    bool quick = false;
    std::string scene = "config/scenes/clutter.yaml";
    std::string simpleScene = "config/scenes/one_box.yaml";
    uint64_t seed = 1;
    std::string pushScenes = "config/scenes/*.yaml";
    int pushSeeds = 2;
    int bulletSamples = 3;
    int domain = 160;
    int timeoutS = 30;
    bool skipLccp = false, skipPush = false, skipRender = false, skipFlow = false;
    bool keepTemp = false;
};

// ---------------------------------------------------------------------------------------------
// Inputs: scenes, the simulated camera, conversions.

// A path as given, else relative to the source tree (so that the defaults work from anywhere).
std::string findFile(const std::string& path)
{
    if (fs::exists(path)) return path;
    const std::string inSource = std::string(SMX_SOURCE_DIR) + "/" + path;
    if (fs::exists(inSource)) return inSource;
    throw std::runtime_error("no file " + path + " (nor " + inSource + ")");
}

std::vector<std::string> globFiles(const std::string& pattern)
{
    std::vector<std::string> out;
    for (const std::string& p : {pattern, std::string(SMX_SOURCE_DIR) + "/" + pattern}) {
        glob_t g{};
        if (::glob(p.c_str(), 0, nullptr, &g) == 0) {
            for (size_t i = 0; i < g.gl_pathc; ++i)
                if (fs::is_regular_file(g.gl_pathv[i])) out.emplace_back(g.gl_pathv[i]);
        }
        globfree(&g);
        if (!out.empty() || pattern.front() == '/') break;
    }
    std::sort(out.begin(), out.end());
    if (out.empty()) throw std::runtime_error("no scene file matches " + pattern);
    return out;
}

sim::Scene scene(const std::string& file)
{
    sim::Scene s = sim::loadScene(file);
    if (s.name.empty()) s.name = fs::path(file).stem().string();
    return s;
}

// The TabletopSimulator plugin's defaults: 640x480, Kinect-like intrinsics, camera at (0, -0.7, 0.7)
// looking at the table centre, noise and shading on, seeded.
sim::Renderer renderer(uint64_t seed)
{
    sim::NoiseOptions noise;
    noise.seed = seed;
    return sim::Renderer(sim::Camera{}, noise);
}


// As scenarios/lccp_push_verification.yaml configures the LccpSegmenter: P1, ground plane removed.
lccp::LccpParams lccpParams()
{
    lccp::LccpParams p = lccp::LccpParams::preset(lccp::Preset::P1);
    p.remove_ground_plane = true;
    return p;
}

// ---------------------------------------------------------------------------------------------
// 1. LCCP: direct PCL, the library, the component.

// More minor faults than this in one round (4 MB of fresh pages): the host's allocator gave memory
// back to the kernel and took it again.
constexpr long kFaultBurst = 1000;

struct LccpFigures
{
    bool ok = false;
    std::string error;
    std::string scene;
    size_t validPoints = 0;
    std::string componentParams; // the component's own log line with its parameters
    std::vector<double> direct, directGround, directSupervoxels, directLccp, directTeardown;
    std::vector<double> library, libraryGround, librarySupervoxels, libraryLccp;
    std::vector<double> endToEnd, labels, segmentsOut, component;
    std::vector<double> outsideComponent; // end to end minus last_ms, per round
    std::vector<double> componentQuiet;   // last_ms of the rounds without a page-fault burst in the host
    int faultBursts = 0;                  // rounds with more than kFaultBurst faults in the host
    std::vector<double> directFaults, libraryFaults, componentFaults; // minor page faults per call
    std::set<size_t> segDirect, segLibrary, segComponent;             // segments found, over all samples
    size_t supervoxels = 0, groundPoints = 0;
    int statusMissing = 0;
    ConversionTimes conversions;
};

// One round's measurement of each row; `keep` false during the warm-up. `trace` collects the
// round's figures for SMX_BENCH_DEBUG.
struct LccpRound
{
    const pcl::PointCloud<pcl::PointXYZRGBA>& cloud;
    const lccp::LccpParams& params;
    Executor& worker; // the in-process rows run here, as the component's input callback runs on its executor
    LccpFigures& f;
    std::string trace;

    void direct(bool keep)
    {
        DirectLccp d;
        double copyMs = 0;
        long faults = 0;
        worker.runSync([&] {
            const auto t0 = Clock::now();
            auto work = std::make_shared<pcl::PointCloud<pcl::PointXYZRGBA>>(cloud); // not part of the row
            copyMs = millis(Clock::now() - t0);
            faults = threadMinorFaults();
            d = segmentDirect(work, params);
            faults = threadMinorFaults() - faults;
        });
        trace += fmt::format(" direct {:.1f} ({:.1f}+{:.1f}+{:.1f}+free {:.1f}; copy {:.1f}) faults {};", d.totalMs,
                             d.groundMs, d.supervoxelsMs, d.lccpMs, d.teardownMs, copyMs, faults);
        f.segDirect.insert(d.segments);
        f.supervoxels = d.supervoxels;
        f.groundPoints = d.groundPoints;
        if (!keep) return;
        f.direct.push_back(d.totalMs);
        f.directFaults.push_back(double(faults));
        f.directGround.push_back(d.groundMs);
        f.directSupervoxels.push_back(d.supervoxelsMs);
        f.directLccp.push_back(d.lccpMs);
        f.directTeardown.push_back(d.teardownMs);
    }

    void library(bool keep)
    {
        lccp::LccpResult l;
        double ms = 0;
        long faults = 0;
        worker.runSync([&] {
            faults = threadMinorFaults();
            const auto t0 = Clock::now();
            l = lccp::LccpSegmenter(params).segment(cloud);
            ms = millis(Clock::now() - t0);
            faults = threadMinorFaults() - faults;
        });
        trace += fmt::format(" library {:.1f} ({:.1f}+{:.1f}+{:.1f}) faults {};", ms, 1e3 * l.seconds_ground,
                             1e3 * l.seconds_supervoxels, 1e3 * l.seconds_lccp, faults);
        f.segLibrary.insert(l.segments.size());
        if (!keep) return;
        f.library.push_back(ms);
        f.libraryFaults.push_back(double(faults));
        f.libraryGround.push_back(1e3 * l.seconds_ground);
        f.librarySupervoxels.push_back(1e3 * l.seconds_supervoxels);
        f.libraryLccp.push_back(1e3 * l.seconds_lccp);
    }

    void component(LccpComponentClient& client, bool keep)
    {
        const ComponentRun c = client.run();
        trace += fmt::format(" component {:.1f} e2e {:.1f} faults {};", c.componentMs, c.endToEndMs, c.minorFaults);
        f.segComponent.insert(c.segments);
        if (!keep) return;
        f.endToEnd.push_back(c.endToEndMs);
        f.componentFaults.push_back(double(c.minorFaults));
        f.labels.push_back(c.labelsMs);
        f.segmentsOut.push_back(c.segmentsMs);
        if (c.componentMs < 0) {
            ++f.statusMissing;
            return;
        }
        f.component.push_back(c.componentMs);
        f.outsideComponent.push_back(c.endToEndMs - c.componentMs);
        if (c.minorFaults > kFaultBurst)
            ++f.faultBursts;
        else
            f.componentQuiet.push_back(c.componentMs);
    }
};

LccpFigures runLccp(const Options& o, const std::string& tmp)
{
    LccpFigures f;
    try {
        const sim::Scene sc = scene(findFile(o.scene));
        f.scene = sc.name;
        sim::World world(sc);
        world.settle(5.0);
        sim::Renderer r = renderer(o.seed);
        const sim::RenderedCloud frame = r.render(world);
        f.validPoints = frame.valid();
        const pcl::PointCloud<pcl::PointXYZRGBA> cloud = sim::toPcl(frame);
        const lccp::LccpParams params = lccpParams();

        LccpComponentClient::Config cc;
        cc.domain = o.domain;
        cc.tmpDir = tmp;
        cc.smxBinary = SMX_BENCH_SMX_BINARY;
        cc.removeGroundPlane = params.remove_ground_plane;
        cc.timeout = std::chrono::seconds(o.timeoutS);
        LccpComponentClient client(cc);
        client.setCloud(frame.width, frame.height, frame.xyz, frame.rgb);
        f.componentParams = client.parametersLine();

        // Interleaved, the order rotating every round, so that a load change on the machine
        // reaches all three rows alike.
        const bool debug = std::getenv("SMX_BENCH_DEBUG") != nullptr;
        Executor worker("bench_lccp");
        for (int round = 0; round < o.warmup + o.samples; ++round) {
            const bool keep = round >= o.warmup;
            LccpRound one{cloud, params, worker, f, fmt::format("[lccp round {}]", round)};
            for (int k = 0; k < 3; ++k) {
                const int row = (round + k) % 3;
                if (row == 0) one.direct(keep);
                if (row == 1) one.library(keep);
                if (row == 2) one.component(client, keep);
            }
            if (debug) std::cerr << one.trace << "\n";
        }
        const std::vector<uint32_t> labels = lccp::LccpSegmenter(params).segment(cloud).labels;
        worker.runSync([&] { f.conversions = timeConversions(frame, labels, o.samples); });
        f.ok = true;
    } catch (const std::exception& e) {
        f.error = e.what();
    }
    return f;
}

// ---------------------------------------------------------------------------------------------
// 2. Push analysis.

struct PushSample
{
    std::string scene;
    uint64_t seed = 0;
    int push = 0;
    double ms = 0;
    size_t changed = 0;
    bool verified = false;
};

struct PushFigures
{
    bool ok = false;
    std::string error;
    size_t scenes = 0;
    int runs = 0;
    std::vector<PushSample> pushes;
    std::vector<double> ms() const
    {
        std::vector<double> v;
        for (const PushSample& p : pushes)
            v.push_back(p.ms);
        return v;
    }
};

// One run of the loop of scenarios/lccp_push_verification.yaml, in-process: render, LCCP,
// then push, re-render and analyse until the session is done; only the analysis is timed.
void pushRun(const sim::Scene& sc, uint64_t seed, PushFigures& f)
{
    sim::World world(sc);
    world.settle(5.0);
    sim::Renderer r = renderer(seed);
    sim::RenderedCloud frame = r.render(world);
    const lccp::LccpResult segmentation = lccp::LccpSegmenter(lccpParams()).segment(sim::toPcl(frame));

    // The PushVerifier plugin's property defaults: the session's own (session.h, the paper's values).
    push_verifier::VerificationSession session{push_verifier::SessionParams{}};
    std::optional<push_verifier::PushPlan> plan = session.start(perception::rgbdCopy(frame), segmentation.labels);
    while (plan) {
        // As TabletopSimulator::onPush: contact and direction in the camera frame.
        sim::PushParams pp =
            sim::pushInWorld(r.camera().pose, plan->contact.cast<double>(), plan->direction.cast<double>());
        pp.distance = plan->distance;
        pp.speed = plan->speed;
        world.push(pp);
        frame = r.render(world);
        push_verifier::RgbdCloud after = perception::rgbdCopy(frame); // not timed
        std::optional<push_verifier::PushPlan> next;
        const auto t0 = Clock::now();
        const push_verifier::StepReport s = session.afterPush(std::move(after), next);
        const double ms = millis(Clock::now() - t0);
        f.pushes.push_back({sc.name, seed, s.push, ms, s.changedPoints, s.verified});
        plan = next;
    }
    ++f.runs;
}

PushFigures runPush(const Options& o)
{
    PushFigures f;
    try {
        std::vector<sim::Scene> scenes;
        for (const std::string& file : globFiles(o.pushScenes))
            scenes.push_back(scene(file));
        f.scenes = scenes.size();
        for (int seed = 1; seed <= o.pushSeeds; ++seed)
            for (const sim::Scene& sc : scenes)
                pushRun(sc, uint64_t(seed), f);
        if (f.pushes.empty()) throw std::runtime_error("no run made a push");
        f.ok = true;
    } catch (const std::exception& e) {
        f.error = e.what();
    }
    return f;
}

// ---------------------------------------------------------------------------------------------
// 3. Render.

struct RenderFigures
{
    bool ok = false;
    std::string error;
    std::string scene;
    size_t objects = 0, shapes = 0;
    std::vector<double> render, plane, bullet;
    size_t valid = 0, bulletHits = 0, planeHits = 0;
    double agreement1mm = 0, agreement1cm = 0; // of pixels both hit without noise: share with |dz| below
};

RenderFigures runRender(const std::string& file, const Options& o)
{
    RenderFigures f;
    try {
        const sim::Scene sc = scene(findFile(file));
        f.scene = sc.name;
        f.objects = sc.objects.size();
        sim::World world(sc);
        world.settle(5.0);
        const std::vector<sim::WorldShape> shapes = world.shapes();
        f.shapes = shapes.size();
        sim::Renderer r = renderer(o.seed);
        for (int i = 0; i < o.warmup + o.samples; ++i) {
            auto t0 = Clock::now();
            const sim::RenderedCloud c = r.render(shapes);
            const double renderMs = millis(Clock::now() - t0);
            t0 = Clock::now();
            const sim::RenderedCloud p = onePlaneCloud(r.camera(), sc.table.topZ());
            const double planeMs = millis(Clock::now() - t0);
            if (i < o.warmup) continue;
            f.render.push_back(renderMs);
            f.plane.push_back(planeMs);
            f.valid = c.valid();
            f.planeHits = p.valid();
        }
        const BulletRayCaster bullet(shapes); // built once, not timed
        sim::RenderedCloud b;
        for (int i = 0; i < o.bulletSamples; ++i) {
            const auto t0 = Clock::now();
            b = bullet.cast(r.camera());
            f.bullet.push_back(millis(Clock::now() - t0));
        }
        f.bulletHits = b.valid();
        // The same geometry? Compare with a noise-free render (no quantization, no missing pixels
        // from noise; grazing-angle and range cuts stay).
        sim::NoiseOptions clean;
        clean.enabled = false;
        sim::Renderer exact(r.camera(), clean);
        const sim::RenderedCloud e = exact.render(shapes);
        size_t both = 0, within1mm = 0, within1cm = 0;
        for (size_t i = 0; o.bulletSamples > 0 && i < e.labels.size(); ++i) {
            const float ze = e.xyz[3 * i + 2], zb = b.xyz[3 * i + 2];
            if (!std::isfinite(ze) || !std::isfinite(zb)) continue;
            ++both;
            within1mm += std::abs(ze - zb) < 0.001f;
            within1cm += std::abs(ze - zb) < 0.01f;
        }
        f.agreement1mm = both ? double(within1mm) / double(both) : 0;
        f.agreement1cm = both ? double(within1cm) / double(both) : 0;
        f.ok = true;
    } catch (const std::exception& e) {
        f.error = e.what();
    }
    return f;
}

// ---------------------------------------------------------------------------------------------
// 4. Simulator -> verifier, end to end.

struct FlowFigures
{
    bool ok = false;
    std::string error;
    std::vector<double> copying, views; // ms per cloud: render stamp -> the verifier's RgbdCloud
    int skipped = 0;                    // clouds not counted (another cloud came in between)
};

std::string metricOf(const msg::ComponentStatus& s, const std::string& key)
{
    for (const auto& kv : s.metrics())
        if (kv.key() == key) return kv.value();
    return "";
}

// Two TabletopSimulator -> PushVerifier pairs, each component in its own `smx host`: "copy" with
// $SMX_CLOUD_VIEWS=off, "view" with the views. A push sent here into empty table (5 mm, moving
// nothing) makes a simulator render and publish one cloud; the verifier's metrics say how long that
// cloud took from its render (the stamp, taken before any copy) to its RgbdCloud (cloud_ms), and how
// many it has received (clouds). Its labels input has a writer here that never writes, so the
// verifier connects but starts no session.
FlowFigures runFlow(const Options& o, const std::string& tmp)
{
    FlowFigures f;
    const std::vector<std::string> modes = {"copy", "view"};
    std::vector<std::unique_ptr<Child>> hosts;
    try {
        const std::string scenario = fmt::format("bench_flow_{}", getpid());
        const std::string file = tmp + "/flow.yaml";
        {
            std::ofstream y(file);
            y << "# Generated by smx_bench_perception: simulator -> verifier, copying and by view.\n"
              << "scenario: " << scenario << "\ndomain: " << o.domain << "\ncomponents:\n";
            for (const std::string& m : modes) {
                const std::string t = "/bench/flow/" + m;
                y << "  - name: sim_" << m << "\n    type: TabletopSimulator\n    process: sim_" << m << "\n"
                  << "    properties: {scene: \"" << findFile("config/scenes/two_boxes.yaml") << "\", seed: 1}\n"
                  << "    inputs: {push: " << t << "/push}\n"
                  << "    outputs: {cloud: " << t << "/points, ground_truth: " << t << "/ground_truth, hand: " << t
                  << "/hand, push_result: " << t << "/push_result}\n"
                  << "  - name: ver_" << m << "\n    type: PushVerifier\n    process: ver_" << m << "\n"
                  << "    inputs: {cloud: " << t << "/points, labels: " << t << "/labels, push_result: " << t
                  << "/push_result}\n"
                  << "    outputs: {push: " << t << "/verifier_push, hypotheses: " << t << "/hypotheses, verified: " << t
                  << "/verified}\n";
            }
            if (!y) throw std::runtime_error("cannot write " + file);
        }
        for (const std::string& m : modes) {
            // The hosts inherit it (set before this process has DDS threads that could read it).
            setenv("SMX_CLOUD_VIEWS", m == "copy" ? "off" : "on", 1);
            for (const std::string& p : {"ver_" + m, "sim_" + m}) {
                hosts.push_back(spawn("smx host " + p,
                                      {SMX_BENCH_SMX_BINARY, "host", "--scenario", file, "--process", p, "--domain",
                                       std::to_string(o.domain)},
                                      tmp + "/" + p + ".log", SIGTERM));
            }
        }
        unsetenv("SMX_CLOUD_VIEWS");
        Client client(o.domain);
        StatusWatcher watcher(client);
        std::map<std::string, std::unique_ptr<Writer<msg::PushCommand>>> push;
        std::map<std::string, std::unique_ptr<Writer<msg::LabeledPointCloud>>> labels;
        for (const std::string& m : modes) {
            push[m] = std::make_unique<Writer<msg::PushCommand>>(client, "/bench/flow/" + m + "/push");
            labels[m] = std::make_unique<Writer<msg::LabeledPointCloud>>(client, "/bench/flow/" + m + "/labels");
        }
        auto status = [&](const StatusWatcher::Statuses& all, const std::string& name) -> const msg::ComponentStatus* {
            auto it = all.find(name);
            return it != all.end() && it->second.scenario() == scenario ? &it->second : nullptr;
        };
        auto clouds = [&](const StatusWatcher::Statuses& all, const std::string& m) {
            const msg::ComponentStatus* s = status(all, "ver_" + m);
            const std::string c = s ? metricOf(*s, "clouds") : "";
            return c.empty() ? 0 : std::stoi(c);
        };
        auto matched = [](const Writer<msg::PushCommand>& w) { return w.matched() >= 1; };
        waitUntil(
            [&] {
                const auto all = watcher.latest();
                for (const std::string& m : modes) {
                    const msg::ComponentStatus* v = status(all, "ver_" + m);
                    const msg::ComponentStatus* sim = status(all, "sim_" + m);
                    if (!v || !sim || v->state() != "connected" || sim->state() != "connected" || clouds(all, m) < 1 ||
                        !matched(*push[m]))
                        return false;
                }
                return true;
            },
            *hosts.front(), std::chrono::seconds(o.timeoutS), "both simulator -> verifier pairs to connect");
        // A reader's first 2 s get every cloud serialized too (OutputPort::kFreshCompanion): past them.
        std::this_thread::sleep_for(std::chrono::milliseconds(2500));
        for (int round = 0; round < o.warmup + o.samples; ++round) {
            for (int k = 0; k < 2; ++k) {
                const std::string& m = modes[size_t((round + k) % 2)];
                const int before = clouds(watcher.latest(), m);
                msg::PushCommand c;
                c.header().frame_id("world");
                c.contact_point().x(0.5);
                c.contact_point().y(0.35);
                c.contact_point().z(0.02);
                c.direction().x(1.0);
                c.distance(0.005);
                c.speed(0.5);
                if (!push[m]->write(c)) throw std::runtime_error("could not write a push to sim_" + m);
                std::string ms;
                int now = before;
                const bool got = watcher.waitFor(
                    [&](const StatusWatcher::Statuses& all) {
                        now = clouds(all, m);
                        if (now <= before) return false;
                        ms = metricOf(*status(all, "ver_" + m), "cloud_ms");
                        return true;
                    },
                    std::chrono::seconds(o.timeoutS));
                if (!got) throw std::runtime_error("ver_" + m + " did not receive the cloud of a push (log: " + tmp + ")");
                if (round < o.warmup) continue;
                if (now != before + 1 || ms.empty()) {
                    ++f.skipped;
                    continue;
                }
                (m == "copy" ? f.copying : f.views).push_back(std::stod(ms));
            }
        }
        push.clear();
        labels.clear();
        f.ok = !f.copying.empty() && !f.views.empty();
        if (!f.ok) f.error = "no cloud counted";
    } catch (const std::exception& e) {
        f.error = e.what();
    }
    for (auto& h : hosts)
        h->stop(SIGTERM, std::chrono::seconds(3));
    return f;
}

// ---------------------------------------------------------------------------------------------
// Report.

std::string passMiss(bool ok)
{
    return ok ? "PASS" : "MISS";
}

std::string ms3(const std::vector<double>& v)
{
    if (v.empty()) return fmt::format("{:>10} {:>10} {:>10}", "-", "-", "-");
    return fmt::format("{:>7.1f} ms {:>7.1f} ms {:>7.1f} ms", median(v), percentile(v, 90),
                       *std::min_element(v.begin(), v.end()));
}

std::string joined(const std::set<size_t>& s)
{
    std::string out;
    for (size_t v : s)
        out += (out.empty() ? "" : "/") + std::to_string(v);
    return out;
}

void printLccp(const LccpFigures& f, const Options& o)
{
    const lccp::LccpParams p = lccpParams();
    std::cout << fmt::format(
        "\nLCCP on one 640x480 cloud ({} scene, seed {}, {} valid points): P1 (v {} cm, s {} cm, "
        "n_filter {}), beta {} deg, ground plane removed; {} rounds after {} warm-up, interleaved\n",
        f.scene, o.seed, f.validPoints, 100 * p.voxel_resolution, 100 * p.seed_resolution, p.n_filter,
        p.concavity_tolerance_deg, o.samples, o.warmup);
    if (!f.ok) {
        std::cout << "  could not run: " << f.error << "\n";
        return;
    }
    const double base = median(f.direct);
    std::cout << fmt::format("  {:<50} {:>10} {:>10} {:>10} {:>9} {:>9} {:>13}\n", "row", "median", "p90", "min",
                             "segments", "vs direct", "page faults");
    auto row = [&](const std::string& name, const std::vector<double>& v, const std::string& segs,
                   const std::vector<double>& faults) {
        const std::string pf = faults.empty() ? ""
                                              : fmt::format("{:>6.0f} {:>6.0f}", median(faults),
                                                            *std::max_element(faults.begin(), faults.end()));
        std::cout << fmt::format("  {:<50} {} {:>9} {:>8.3f}x {:>13}\n", name, ms3(v), segs,
                                 base > 0 ? median(v) / base : 0, pf);
    };
    row("direct PCL (SAC plane + supervoxels + LCCP)", f.direct, joined(f.segDirect), f.directFaults);
    row("smx_lccp library, LccpSegmenter::segment()", f.library, joined(f.segLibrary), f.libraryFaults);
    row("component, cloud received -> published (last_ms)", f.component, joined(f.segComponent), {});
    row("component, end to end (write -> both taken here)", f.endToEnd, joined(f.segComponent), f.componentFaults);
    std::cout << "  (page faults: minor faults per call, median and max; the component's are its host process's, "
                 "all threads, write() to both outputs taken)\n";
    std::cout << fmt::format("  rounds with a page-fault burst in the host (> {} faults): {} of {}; without them, "
                             "received -> published median {:.1f} ms ({:.3f}x)\n",
                             kFaultBurst, f.faultBursts, f.component.size(), median(f.componentQuiet),
                             base > 0 ? median(f.componentQuiet) / base : 0);
    std::cout << fmt::format(
        "  direct PCL, median: ground plane {:.1f} ms, supervoxels (2 refinements) {:.1f} ms, LCCP + "
        "relabel {:.1f} ms, freeing {:.1f} ms ({} supervoxels, {} ground points)\n",
        median(f.directGround), median(f.directSupervoxels), median(f.directLccp), median(f.directTeardown),
        f.supervoxels, f.groundPoints);
    std::cout << fmt::format(
        "  library, median: ground plane {:.1f} ms, supervoxels {:.1f} ms, LCCP + segment statistics "
        "{:.1f} ms (the rest: input copy and checks, freeing)\n",
        median(f.libraryGround), median(f.librarySupervoxels), median(f.libraryLccp));
    std::cout << fmt::format(
        "  the component's conversions alone, in-process, median: message -> PCL {:.1f} ms, PCL + labels "
        "-> message {:.1f} ms\n",
        median(f.conversions.toPclMs), median(f.conversions.fromPclMs));
    std::cout << fmt::format(
        "  end to end, median: LabeledPointCloud taken {:.1f} ms, SegmentGraph taken {:.1f} ms after "
        "write(); end to end minus last_ms {:.1f} ms (transport both ways, take, hand-off)\n",
        median(f.labels), median(f.segmentsOut), median(f.outsideComponent));
    if (!f.componentParams.empty()) std::cout << "  the component's log: \"" << f.componentParams << "\"\n";
    if (f.statusMissing) {
        std::cout << fmt::format("  {} of {} rounds without a status carrying last_ms (not counted)\n", f.statusMissing,
                                 o.samples);
    }
    if (f.segDirect.size() > 1 || f.segDirect != f.segLibrary || f.segLibrary != f.segComponent)
        std::cout << "  note: the rows found different numbers of segments (see the segments column)\n";
}

void printPush(const PushFigures& f, const Options& o)
{
    std::cout << fmt::format("\nPush analysis (VerificationSession::afterPush: change detection, x-means, ICP motion, "
                             "verification, next push), {} scenes x {} seeds\n",
                             f.scenes, o.pushSeeds);
    if (!f.ok) {
        std::cout << "  could not run: " << f.error << "\n";
        return;
    }
    std::cout << fmt::format("  {:<14} {:>6} {:>10} {:>10} {:>10}  {}\n", "scene", "pushes", "median", "p90", "max",
                             "per push (ms, * verified)");
    std::vector<std::string> order;
    std::map<std::string, std::vector<const PushSample*>> byScene;
    for (const PushSample& p : f.pushes) {
        if (!byScene.count(p.scene)) order.push_back(p.scene);
        byScene[p.scene].push_back(&p);
    }
    for (const std::string& s : order) {
        std::vector<double> v;
        std::string list;
        for (const PushSample* p : byScene[s]) {
            v.push_back(p->ms);
            list += fmt::format("{}{:.0f}{}", list.empty() ? "" : " ", p->ms, p->verified ? "*" : "");
        }
        std::cout << fmt::format("  {:<14} {:>6} {:>7.0f} ms {:>7.0f} ms {:>7.0f} ms  {}\n", s, v.size(), median(v),
                                 percentile(v, 90), *std::max_element(v.begin(), v.end()), list);
    }
    const std::vector<double> all = f.ms();
    const size_t over = size_t(std::count_if(all.begin(), all.end(), [](double m) { return m > 500; }));
    std::cout << fmt::format(
        "  {:<14} {:>6} {:>7.0f} ms {:>7.0f} ms {:>7.0f} ms  ({} runs; {} of {} pushes over 0.5 s)\n", "all",
        all.size(), median(all), percentile(all, 90), *std::max_element(all.begin(), all.end()), f.runs, over,
        all.size());
    std::vector<const PushSample*> slow;
    for (const PushSample& p : f.pushes)
        slow.push_back(&p);
    std::sort(slow.begin(), slow.end(), [](const PushSample* a, const PushSample* b) { return a->ms > b->ms; });
    std::cout << "  slowest:";
    for (size_t i = 0; i < slow.size() && i < 4; ++i) {
        std::cout << fmt::format("{} {} seed {} push {} {:.0f} ms ({} changed points)", i ? "," : "", slow[i]->scene,
                                 slow[i]->seed, slow[i]->push, slow[i]->ms, slow[i]->changed);
    }
    std::cout << "\n  baseline (fixed reference, not measured here): the push paper's 2-5 s after each push on a "
                 "quad-core PC (section V-A)\n";
}

void printRender(const std::vector<RenderFigures>& rs, const Options& o)
{
    std::cout << fmt::format(
        "\nRender of a 640x480 cloud, noise and shading on; {} samples after {} warm-up (Bullet: {})\n", o.samples,
        o.warmup, o.bulletSamples);
    std::cout << fmt::format("  {:<44} {:>10} {:>10} {:>10} {:>8} {:>9}\n", "scene / row", "median", "p90", "min",
                             "points", "vs render");
    for (const RenderFigures& f : rs) {
        if (!f.ok) {
            std::cout << fmt::format("  {}: could not run: {}\n", f.scene.empty() ? "?" : f.scene, f.error);
            continue;
        }
        const double base = median(f.render);
        std::cout << fmt::format("  {} ({} objects, {} primitives with the table)\n", f.scene, f.objects, f.shapes);
        auto row = [&](const std::string& name, const std::vector<double>& v, size_t points) {
            std::cout << fmt::format("    {:<42} {} {:>8} {:>8.2f}x\n", name, ms3(v), points,
                                     base > 0 && !v.empty() ? median(v) / base : 0);
        };
        row("Renderer::render (analytic ray cast)", f.render, f.valid);
        row("Bullet rayTest per pixel, no noise", f.bullet, f.bulletHits);
        row("one plane per pixel, no noise (floor)", f.plane, f.planeHits);
        if (!f.bullet.empty()) {
            std::cout << fmt::format(
                "    Bullet vs noise-free render: of the pixels both hit, {:.1f} % agree within 1 mm, "
                "{:.1f} % within 1 cm\n",
                100 * f.agreement1mm, 100 * f.agreement1cm);
        }
    }
}

void printFlow(const FlowFigures& f, const Options& o)
{
    std::cout << fmt::format(
        "\nSimulator -> verifier, end to end: one 640x480 cloud from the render (its stamp) to the verifier's "
        "RgbdCloud, each component in its own `smx host`; {} clouds per path after {} warm-up, interleaved\n",
        o.samples, o.warmup);
    if (!f.ok) {
        std::cout << "  could not run: " << f.error << "\n";
        return;
    }
    const double base = median(f.copying);
    std::cout << fmt::format("  {:<62} {:>10} {:>10} {:>10} {:>9}\n", "path", "median", "p90", "min", "vs before");
    auto row = [&](const std::string& name, const std::vector<double>& v) {
        std::cout << fmt::format("  {:<62} {} {:>8.3f}x\n", name, ms3(v), base > 0 ? median(v) / base : 0);
    };
    row("before: copying (SMX_CLOUD_VIEWS=off), 5 copies", f.copying);
    row("after: by view (loan -> view), 2 copies", f.views);
    std::cout << "  (copies: render -> message -> shared sample -> message -> queue -> RgbdCloud, against render -> "
                 "loan -> RgbdCloud; counted by ctest 'cloud path: ...')\n";
    if (f.skipped) std::cout << fmt::format("  {} clouds not counted (another cloud came in between)\n", f.skipped);
}

// One line per target: PASS or MISS, or ERROR when it could not be measured.
void printTargets(const Options& o, const LccpFigures& lccpF, const PushFigures& pushF,
                  const std::vector<RenderFigures>& renderF, const FlowFigures& flowF)
{
    if (!o.skipFlow) {
        std::cout << "\nTargets\n";
        if (flowF.ok) {
            const double before = median(flowF.copying), after = median(flowF.views);
            std::cout << fmt::format("simulator -> verifier end to end, median: {:.2f} ms by view vs {:.2f} ms copying "
                                     "({:.3f}x) (target: lower) {}\n",
                                     after, before, before > 0 ? after / before : 0, passMiss(after < before));
        } else {
            std::cout << "simulator -> verifier end to end: not measured ERROR\n";
        }
    }
    if (o.skipFlow) std::cout << "\nTargets\n";
    if (!o.skipLccp) {
        if (lccpF.ok && !lccpF.direct.empty() && !lccpF.component.empty()) {
            // Issue 3: "from cloud received to segments published", i.e. the component's last_ms; end
            // to end (both DDS transfers added) is printed beside it.
            const double base = median(lccpF.direct);
            const double e2e = median(lccpF.endToEnd) / base, inside = median(lccpF.component) / base;
            std::cout << fmt::format(
                "LCCP component vs direct PCL, median: {:.3f}x received -> published ({:.3f}x end to "
                "end) (target <= 1.15x) {}\n",
                inside, e2e, passMiss(inside <= 1.15));
        } else {
            std::cout << "LCCP component vs direct PCL: not measured ERROR\n";
        }
    }
    if (!o.skipPush) {
        if (pushF.ok) {
            const std::vector<double> all = pushF.ms();
            const double p90 = percentile(all, 90) / 1000;
            std::cout << fmt::format(
                "push analysis per push: p90 {:.2f} s, median {:.2f} s, max {:.2f} s over {} pushes "
                "(target <= 0.5 s, judged on p90; paper 2-5 s) {}\n",
                p90, median(all) / 1000, *std::max_element(all.begin(), all.end()) / 1000, all.size(),
                passMiss(p90 <= 0.5));
        } else {
            std::cout << "push analysis: not measured ERROR\n";
        }
    }
    if (!o.skipRender) {
        for (const RenderFigures& f : renderF) {
            if (!f.ok) {
                std::cout << "render: not measured ERROR\n";
                continue;
            }
            const double p90 = percentile(f.render, 90);
            std::cout << fmt::format(
                "render VGA, {}: p90 {:.1f} ms, median {:.1f} ms (target <= 100 ms, judged on p90) {}\n", f.scene, p90,
                median(f.render), passMiss(p90 <= 100));
        }
    }
}

int runBenchmark(const Options& o)
{
    char tmpl[] = "/tmp/smx_bench_perception.XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error(std::string("mkdtemp: ") + strerror(errno));
    const std::string tmp = tmpl;
    std::cout << fmt::format("smx_bench_perception: LCCP on {} (seed {}), {} rounds; push analysis over {} x {} seeds; "
                             "render of {} and {}, {} samples; domain {}\n",
                             o.scene, o.seed, o.samples, o.pushScenes, o.pushSeeds, o.scene, o.simpleScene, o.samples,
                             o.domain)
              << std::flush;

    LccpFigures lccpF;
    PushFigures pushF;
    std::vector<RenderFigures> renderF;
    FlowFigures flowF;
    if (!o.skipFlow) {
        // First: its hosts are spawned before this process has DDS threads (they inherit $SMX_CLOUD_VIEWS).
        std::cout << "running: simulator -> verifier (copying and by view, in `smx host`s) ...\n" << std::flush;
        flowF = runFlow(o, tmp);
    }
    if (!o.skipLccp) {
        std::cout << "running: LCCP (direct PCL, library, component in `smx host`) ...\n" << std::flush;
        lccpF = runLccp(o, tmp);
    }
    if (!o.skipPush) {
        std::cout << "running: push analysis ...\n" << std::flush;
        pushF = runPush(o);
    }
    if (!o.skipRender) {
        std::cout << "running: render ...\n" << std::flush;
        renderF.push_back(runRender(o.scene, o));
        renderF.push_back(runRender(o.simpleScene, o));
    }

    bool failed = false;
    if (!o.skipLccp) {
        printLccp(lccpF, o);
        failed = failed || !lccpF.ok;
    }
    if (!o.skipPush) {
        printPush(pushF, o);
        failed = failed || !pushF.ok;
    }
    if (!o.skipRender) {
        printRender(renderF, o);
        for (const RenderFigures& f : renderF)
            failed = failed || !f.ok;
    }

    if (!o.skipFlow) {
        printFlow(flowF, o);
        failed = failed || !flowF.ok;
    }

    printTargets(o, lccpF, pushF, renderF, flowF);

    return finishRun(failed, o.keepTemp, tmp, "logs and the generated scenario");
}

} // namespace
} // namespace smx::bench

int main(int argc, char** argv)
{
    using namespace smx::bench;
    Options o;
    CLI::App app{"smx_bench_perception: LCCP component vs direct PCL, push analysis time, simulator render time, "
                 "simulator -> verifier end to end by view vs copying"};
    app.add_option("--samples", o.samples, "LCCP rounds and renders measured (default 30)")
        ->check(CLI::Range(1, 100000));
    app.add_option("--warmup", o.warmup, "LCCP rounds and renders before measuring (default 10)")
        ->check(CLI::Range(0, 1000));
    app.add_flag("--quick", o.quick, "5 samples after 5 warm-up, 1 push seed, 1 Bullet ray cast");
    app.add_option("--scene", o.scene, "scene of the LCCP cloud and the first render (default " + o.scene + ")");
    app.add_option("--simple-scene", o.simpleScene,
                   "second, simple scene of the render (default " + o.simpleScene + ")");
    app.add_option("--seed", o.seed, "seed of the sensor noise for LCCP and render (default 1)");
    app.add_option("--push-scenes", o.pushScenes, "glob of the push analysis' scenes (default " + o.pushScenes + ")");
    app.add_option("--push-seeds", o.pushSeeds, "seeds 1..N per push scene (default 2)")->check(CLI::Range(1, 1000));
    app.add_option("--bullet-samples", o.bulletSamples, "Bullet ray casts per render scene (default 3; 0: none)")
        ->check(CLI::Range(0, 1000));
    app.add_option("--domain", o.domain, "DDS domain of the LCCP component (default 160)")->check(CLI::Range(0, 232));
    app.add_option("--timeout", o.timeoutS, "seconds to wait for the component's start and each of its results")
        ->check(CLI::Range(1, 3600));
    app.add_flag("--skip-lccp", o.skipLccp, "leave out the LCCP benchmark");
    app.add_flag("--skip-push", o.skipPush, "leave out the push analysis");
    app.add_flag("--skip-render", o.skipRender, "leave out the render benchmark");
    app.add_flag("--skip-flow", o.skipFlow, "leave out the simulator -> verifier end to end");
    app.add_flag("--keep-temp", o.keepTemp, "keep the generated scenario and the host's log");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        if (o.quick) {
            if (app.count("--samples") == 0) o.samples = 5;
            if (app.count("--warmup") == 0) o.warmup = 5;
            if (app.count("--push-seeds") == 0) o.pushSeeds = 1;
            if (app.count("--bullet-samples") == 0) o.bulletSamples = 1;
        }
        return runBenchmark(o);
    } catch (const std::exception& e) {
        std::cerr << "smx_bench_perception: error: " << e.what() << "\n";
        return 1;
    }
}
