// smx_bench_segmentation (issue 10, build item 2): LccpSegmenter with PCL's supervoxels (the reference,
// Implementation::Pcl) against the organized implementation (Implementation::Organized), both with PCL's
// LCCP, P1 and the RANSAC ground-plane removal of the main scenario, on the same clouds in the same run,
// the two alternating: data/pcl/milk_cartoon_all_small_clorox.pcd (when present) and the
// simulated scenes of the main scenario (config/scenes/*.yaml rendered as smx eval push-verification
// renders them). Per cloud: median ms of the whole segment() call and of its supervoxels + LCCP part
// (the ground removal is the same code in both), speed-ups, the weighted overlap (appendix B, eq. 6)
// of the organized labels with PCL's, segment counts; then the segmentation measures against the
// simulator's ground truth for both. Targets: >= 2x faster, WOv >= 0.95. Reports; does not assert.
//
// Issue 27, item 4 (room-scale clouds), further sections (--sections):
//   ground  the sampled ground-plane fit (LccpParams::ground_sample_points) against PCL's RANSAC on every
//           point (0), on the same clouds: ms of each, angle and offset between the planes, points whose
//           ground/not-ground differs. Target: <= 30 ms on every VGA cloud.
//   room    data/pcl/five_people.pcd (a corridor with five people, 1.5-10 m) with the issue's settings
//           (P1, ground removal) and with the room settings (P2 seeds, voxels 1.5 cm at 1 m with the single
//           camera transform, max_depth 5 m), both implementations: ms of ground, supervoxels, LCCP, the
//           segment structure, the singleton warning; a picture (input colours beside the segments) to
//           --picture. Target: <= 300 ms for ground + supervoxels + LCCP.
//   osd     (only with --osd DIR, a development measure: no test or default reads mOSD) the scenes
//           DIR/learn*.pcd (fields label x y z rgba): objects and parts WOv (appendix B) and the other
//           measures of the variants (P1, camera transform, max_depth, P2, ground fits, room settings).
//   osd-speed (with --osd DIR; issue 27's "Done when") the same scenes with P1, beta 10 deg, no ground removal,
//           pcl and organized alternating, --repeat runs each: per scene the median ms of the supervoxels
//           (appendix A.1) and of the LCCP stage (A.2-A.4 and the labels), the organized supervoxels' steps
//           (organizedSupervoxels() called alone), WOv (appendix B, eq. 6) of both against the ground truth
//           and against each other; the medians over the scenes beside the baseline (before the speed-up).
//           Targets: sv + LCCP >= 3x faster than pcl (median), organized <= 120 ms, WOv within 0.005.
#include "bench_process.h"

#include <smx/evaluator/measures.h>
#include <smx/evaluator/report.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/lccp/organized_supervoxels.h>
#include <smx/simulator/pcl_cloud.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <opencv2/core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glob.h>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace sim = smx::simulator;
namespace ev = smx::evaluator;
using smx::lccp::Implementation;
using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;
using Clock = std::chrono::steady_clock;

namespace {

using smx::bench::median;

struct Input
{
    std::string name;
    Cloud cloud;
    std::optional<ev::Labels> truth; // simulated scenes only
};

double mean(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v)
        s += x;
    return v.empty() ? 0 : s / double(v.size());
}

std::vector<std::string> globFiles(const std::string& pattern)
{
    std::vector<std::string> out;
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i)
            out.emplace_back(g.gl_pathv[i]);
    ::globfree(&g);
    std::sort(out.begin(), out.end());
    return out;
}

// As smx eval push-verification renders a run: settled world, camera at (0, -0.7, 0.7), Kinect-like noise.
Input renderScene(const std::string& file, uint64_t seed)
{
    const sim::Scene scene = sim::loadScene(file);
    sim::World world(scene);
    world.settle(5.0);
    const sim::RenderedCloud frame = sim::Renderer(sim::Camera(), sim::seededNoise(seed)).render(world);
    Input in;
    in.name = scene.name + " s" + std::to_string(seed);
    in.cloud = sim::toPcl(frame);
    in.truth = ev::withoutInvalidPoints(frame.labels, frame.xyz);
    return in;
}

struct Timed
{
    std::vector<double> total, svLccp, sv;
    LccpResult first;
};

void runOnce(const Cloud& cloud, const LccpParams& p, Timed& t)
{
    const auto t0 = Clock::now();
    LccpResult r = smx::lccp::LccpSegmenter(p).segment(cloud);
    t.total.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    t.svLccp.push_back(1000 * (r.seconds_supervoxels + r.seconds_lccp));
    t.sv.push_back(1000 * r.seconds_supervoxels);
    if (t.total.size() == 1) t.first = std::move(r);
}

struct Measures
{
    std::vector<double> wov, fp, fn, fos, fus, segs;
    void add(const ev::SegmentationScores& s)
    {
        wov.push_back(s.wov), fp.push_back(s.fp), fn.push_back(s.fn), fos.push_back(s.f_os), fus.push_back(s.f_us);
        segs.push_back(double(s.segment_count));
    }
};

// The 1-minute load average (/proc/loadavg), to state how quiet the machine was.
std::string loadAverage()
{
    std::ifstream f("/proc/loadavg");
    std::string one, five, fifteen;
    f >> one >> five >> fifteen;
    return one + " " + five + " " + fifteen;
}

bool loadPcd(const std::string& path, Cloud& cloud)
{
    if (!std::filesystem::exists(path)) {
        std::cout << "WARN: " << path << " not found\n";
        return false;
    }
    return pcl::io::loadPCDFile(path, cloud) == 0;
}

// Room settings of components/lccp/README.md: Tab. II's P2 seeds, depth-dependent voxels of 1.5 cm at 1 m
// (the Kinect's depth step at 5 m is 1.5 % of the depth), nothing beyond 5 m.
LccpParams roomParams(Implementation impl)
{
    LccpParams p = LccpParams::preset(smx::lccp::Preset::P2);
    p.voxel_resolution = 0.015f;
    p.use_single_camera_transform = true;
    p.max_depth = 5.0f;
    p.remove_ground_plane = true;
    p.implementation = impl;
    return p;
}

// ---- ground: the sampled fit against PCL's on every point ----------------------------------------------

void groundSection(const std::vector<Input>& inputs, int repeat)
{
    std::cout << fmt::format("\nground plane: sampled fit (ground_sample_points {}) against PCL's RANSAC on every "
                             "point (0), P1 settings, median of {} runs (PCL's: of {}); load {}\n",
                             LccpParams().ground_sample_points, repeat, std::min(repeat, 3), loadAverage());
    std::cout << fmt::format("  {:<22} {:>9} {:>9} | {:>8} {:>8} {:>9} | {:>8} {:>8}\n", "cloud", "full ms", "sampl ms",
                             "angle", "d diff", "differ", "ground", "found");
    double worst = 0, worstAngle = 0, worstDiffer = 0;
    for (const Input& in : inputs) {
        LccpParams full;
        full.ground_sample_points = 0;
        const LccpParams sampled;
        std::vector<double> tf, ts;
        smx::lccp::GroundPlane gf, gs;
        for (int i = 0; i < repeat; ++i) {
            if (i < 3) {
                gf = smx::lccp::LccpSegmenter(full).groundPlane(in.cloud);
                tf.push_back(1000 * gf.seconds);
            }
            gs = smx::lccp::LccpSegmenter(sampled).groundPlane(in.cloud);
            ts.push_back(1000 * gs.seconds);
        }
        const double dot = gf.plane[0] * gs.plane[0] + gf.plane[1] * gs.plane[1] + gf.plane[2] * gs.plane[2];
        const double angle = std::acos(std::min(1.0, std::abs(dot))) * 180 / M_PI;
        std::size_t differ = 0, finite = 0;
        for (std::size_t i = 0; i < in.cloud.size(); ++i) {
            differ += gf.removed[i] != gs.removed[i];
            finite += pcl::isFinite(in.cloud[i]);
        }
        const double differPct = 100.0 * double(differ) / double(std::max<std::size_t>(1, finite));
        std::cout << fmt::format("  {:<22} {:>9.1f} {:>9.1f} | {:>6.3f}\u00b0 {:>5.1f} mm {:>8.3f}% | {:>8} {:>8}\n",
                                 in.name, median(tf), median(ts), angle, 1000 * (gs.plane[3] - gf.plane[3]), differPct,
                                 gs.points, std::string(gf.found ? "y" : "n") + (gs.found ? "y" : "n"));
        if (in.cloud.size() == 640u * 480u) worst = std::max(worst, median(ts));
        if (in.name.rfind("five_people", 0) != 0) // the room frame: PCL's plane there is not the floor (README)
            worstAngle = std::max(worstAngle, angle), worstDiffer = std::max(worstDiffer, differPct);
    }
    std::cout << "  (baseline, PCL's fit on every point: the issue's 2862 ms on five_people, ~40 ms on a synthetic VGA "
                 "scene)\n";
    std::cout << fmt::format("{} sampled ground fit <= 30 ms on every VGA cloud (slowest {:.1f} ms)\n",
                             worst <= 30 ? "PASS" : "MISS", worst);
    std::cout << fmt::format("     table-top clouds: planes within {:.3f}\u00b0, ground membership differs on at most "
                             "{:.3f}% of the finite points\n",
                             worstAngle, worstDiffer);
}

// ---- room: five_people -----------------------------------------------------------------------------------

struct Structure
{
    std::size_t segments = 0, supervoxels = 0, labeled = 0, cover80 = 0, big = 0;
    double bigCover = 0, singletons = 0;
};

// The segment structure: how many of the largest segments hold 80 % of the labeled points; segments of
// >= 500 points and the fraction of the labeled points they hold; supervoxels that are segments of their own.
Structure structureOf(const LccpResult& r)
{
    Structure s;
    s.segments = r.segments.size();
    s.supervoxels = r.supervoxels;
    std::vector<uint32_t> sizes;
    std::size_t single = 0, inBig = 0;
    for (const auto& seg : r.segments) {
        sizes.push_back(seg.points), s.labeled += seg.points;
        single += seg.supervoxels == 1;
        if (seg.points >= 500) ++s.big, inBig += seg.points;
    }
    std::sort(sizes.rbegin(), sizes.rend());
    std::size_t acc = 0;
    while (s.cover80 < sizes.size() && double(acc) < 0.8 * double(s.labeled))
        acc += sizes[s.cover80++];
    s.bigCover = s.labeled ? double(inBig) / double(s.labeled) : 0;
    s.singletons = r.supervoxels ? double(single) / double(r.supervoxels) : 0;
    return s;
}

void roomSection(const std::string& path, int repeat, const std::string& picture)
{
    Cloud cloud;
    if (!loadPcd(path, cloud)) return;
    std::cout << fmt::format("\nroom: {} ({}x{}), median of {} runs; load {}\n", path, cloud.width, cloud.height,
                             repeat, loadAverage());
    LccpParams issue = LccpParams::preset(smx::lccp::Preset::P1);
    issue.remove_ground_plane = true;
    LccpParams issueOrg = issue;
    issueOrg.implementation = Implementation::Organized;
    const std::vector<std::pair<std::string, LccpParams>> rows{
        {"P1 (issue), pcl", issue},
        {"P1 (issue), organized", issueOrg},
        {"room, pcl", roomParams(Implementation::Pcl)},
        {"room, organized", roomParams(Implementation::Organized)}};
    std::cout << fmt::format("  {:<22} {:>7} {:>7} {:>7} {:>7} | {:>6} {:>6} {:>6} {:>5} {:>5} {:>6} | {}\n",
                             "settings", "ground", "superv", "LCCP", "sum ms", "segs", "sv", "1-sv", "n80", ">=500",
                             "cover", "warning");
    std::vector<LccpResult> firsts;
    double roomOrgMs = 0;
    for (const auto& [name, p] : rows) {
        std::vector<double> g, sv, l, sum;
        LccpResult first;
        for (int i = 0; i < repeat; ++i) {
            LccpResult r = smx::lccp::LccpSegmenter(p).segment(cloud);
            g.push_back(1000 * r.seconds_ground), sv.push_back(1000 * r.seconds_supervoxels);
            l.push_back(1000 * r.seconds_lccp);
            sum.push_back(1000 * (r.seconds_ground + r.seconds_supervoxels + r.seconds_lccp));
            if (i == 0) first = std::move(r);
        }
        const Structure st = structureOf(first);
        std::string warning = first.warning.substr(0, first.warning.find(':'));
        std::cout << fmt::format(
            "  {:<22} {:>7.1f} {:>7.1f} {:>7.1f} {:>7.1f} | {:>6} {:>6} {:>5.0f}% {:>5} {:>5} {:>5.1f}% | "
            "{}\n",
            name, median(g), median(sv), median(l), median(sum), st.segments, st.supervoxels, 100 * st.singletons,
            st.cover80, st.big, 100 * st.bigCover, warning.empty() ? "-" : warning);
        if (name == "room, organized") roomOrgMs = median(sum);
        firsts.push_back(std::move(first));
    }
    std::cout
        << "  (baseline, the issue: P1 with ground removal 38985 segments from 45313 supervoxels in 7538 ms, ground "
           "plane 2862, supervoxels 1849, LCCP 274, no warning)\n";
    std::cout << "  (n80: the fewest segments holding 80 % of the labeled points; 1-sv: supervoxels that are a segment "
                 "alone; cover: share of the labeled points in segments of >= 500 points)\n";
    std::cout << fmt::format("  room settings: ground plane ({:.3f} {:.3f} {:.3f} {:.3f}), {} ground points; organized "
                             "against pcl WOv {:.3f}\n",
                             firsts[3].ground_plane[0], firsts[3].ground_plane[1], firsts[3].ground_plane[2],
                             firsts[3].ground_plane[3], firsts[3].ground_points,
                             ev::evaluateSegmentation(firsts[2].labels, firsts[3].labels).wov);
    std::cout << fmt::format("{} room settings, organized: ground + supervoxels + LCCP <= 300 ms ({:.1f} ms)\n",
                             roomOrgMs <= 300 ? "PASS" : "MISS", roomOrgMs);
    if (picture.empty()) return;
    // Input colours on the left, the room settings' (pcl) segments on the right (label 0 black).
    std::vector<uint8_t> rgb;
    for (const auto& q : cloud)
        rgb.push_back(q.r), rgb.push_back(q.g), rgb.push_back(q.b);
    cv::Mat both;
    cv::hconcat(ev::colourImage(cloud.width, cloud.height, rgb),
                ev::labelImage(cloud.width, cloud.height, firsts[2].labels), both);
    const std::filesystem::path out(picture);
    const auto written =
        ev::ReportWriter(out.parent_path().empty() ? "." : out.parent_path()).writeImage(out.filename().string(), both);
    std::cout << "  picture (colours | room settings, pcl): " << written.string() << "\n";
}

// ---- osd: the mOSD scenes ----------------------------------------------------------------------------------

struct OsdScene
{
    std::string name;
    Cloud cloud;
    ev::Labels objects, parts; // the two ground truths of the paper's Table I
};

std::vector<OsdScene> loadOsd(const std::string& dir)
{
    std::vector<OsdScene> out;
    std::vector<std::string> files = globFiles(dir + "/learn*.pcd");
    std::sort(files.begin(), files.end(), [](const std::string& a, const std::string& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b; // learn2 before learn10
    });
    for (const std::string& f : files) {
        OsdScene s;
        s.name = std::filesystem::path(f).stem().string();
        pcl::PointCloud<pcl::Label> labels;
        if (pcl::io::loadPCDFile(f, s.cloud) != 0 || pcl::io::loadPCDFile(f, labels) != 0) continue;
        // mOSD's labels (its README): 0 no depth, 1-9 the table, 10k .. 10k+9 the parts of object k.
        ev::Labels objects(labels.size()), parts(labels.size());
        for (std::size_t i = 0; i < labels.size(); ++i) {
            const uint32_t l = labels[i].label;
            objects[i] = l >= 10 ? l / 10 : 0;
            parts[i] = l >= 10 ? l : 0;
        }
        std::vector<float> xyz;
        for (const auto& q : s.cloud)
            xyz.push_back(q.x), xyz.push_back(q.y), xyz.push_back(q.z);
        s.objects = ev::withoutInvalidPoints(objects, xyz);
        s.parts = ev::withoutInvalidPoints(parts, xyz);
        out.push_back(std::move(s));
    }
    return out;
}

void osdSection(const std::string& dir, const std::string& implementation)
{
    const std::vector<OsdScene> scenes = loadOsd(dir);
    if (scenes.empty()) {
        std::cout << "WARN: no learn*.pcd in " << dir << "\n";
        return;
    }
    const Implementation impl = smx::lccp::parseImplementation(implementation);
    LccpParams p1 = LccpParams::preset(smx::lccp::Preset::P1); // scenarios/lccp_osd.yaml: P1, no ground removal
    p1.implementation = impl;
    LccpParams ct = p1, depth = p1, full = p1, sampled = p1;
    ct.use_single_camera_transform = true;
    depth.max_depth = 5.0f;
    full.remove_ground_plane = sampled.remove_ground_plane = true;
    full.ground_sample_points = 0;
    LccpParams p2 = LccpParams::preset(smx::lccp::Preset::P2);
    p2.implementation = impl;
    struct Variant
    {
        std::string name;
        LccpParams params;
        std::size_t against; // the row its differences are taken against
    };
    const std::vector<Variant> variants{{"P1 (lccp_osd.yaml)", p1, 0},         {"P1 + camera transform", ct, 0},
                                        {"P1 + max_depth 5", depth, 0},        {"P2", p2, 0},
                                        {"P1 + ground, full fit", full, 4},    {"P1 + ground, sampled", sampled, 4},
                                        {"room settings", roomParams(impl), 0}};
    std::cout << fmt::format("\nmOSD: {} scenes of {}, implementation {}; load {}\n", scenes.size(), dir,
                             implementation, loadAverage());
    std::cout << fmt::format("  {:<24} {:>7} {:>8} | {:>7} {:>8} | {:>6} {:>6} {:>6} {:>6} {:>6} {:>7}\n", "variant",
                             "WOv obj", "d", "WOv prt", "d", "fp", "fn", "F_os", "F_us", "segs", "med ms");
    std::vector<double> objects, parts;
    for (const Variant& v : variants) {
        Measures m, mp;
        std::vector<double> ms;
        for (const OsdScene& s : scenes) {
            const auto t0 = Clock::now();
            const LccpResult r = smx::lccp::LccpSegmenter(v.params).segment(s.cloud);
            ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            m.add(ev::evaluateSegmentation(s.objects, r.labels));
            mp.add(ev::evaluateSegmentation(s.parts, r.labels));
        }
        objects.push_back(mean(m.wov)), parts.push_back(mean(mp.wov));
        std::cout << fmt::format(
            "  {:<24} {:>7.4f} {:>+8.4f} | {:>7.4f} {:>+8.4f} | {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} "
            "{:>6.1f} {:>7.1f}\n",
            v.name, objects.back(), objects.back() - objects[v.against], parts.back(), parts.back() - parts[v.against],
            mean(m.fp), mean(m.fn), mean(m.fos), mean(m.fus), mean(m.segs), median(ms));
    }
    std::cout << "  (mean over the scenes; d: against the first row, the sampled ground fit against the full one; "
                 "fp .. segs: objects)\n";
}

// ---- osd-speed: organized against pcl on the mOSD scenes (issue 27) -------------------------------------

// Medians over the 45 learn scenes (ms) of the per-scene medians, measured before the speed-up: this bench
// with libsmx_lccp.so built from af01055 (LD_LIBRARY_PATH), --repeat 5, load 1.0-1.1 on 2 cores: the
// figures this section prints its own beside.
struct OsdSpeedFigures
{
    double pclSv, pclLccp, pclSum, orgSv, orgLccp, orgSum, orgVoxels, orgNormals, orgSeeds, orgExpand;
};
constexpr OsdSpeedFigures kOsdBaseline{197.8, 15.6, 214.5, 66.1, 9.5, 75.7, 9.1, 4.2, 5.1, 47.7};
constexpr const char* kOsdBaselineNote = "af01055, --repeat 5, load 1.0-1.1";

void osdSpeedSection(const std::vector<OsdScene>& scenes, int repeat, bool perScene)
{
    LccpParams pclP = LccpParams::preset(smx::lccp::Preset::P1); // P1, beta 10 deg, no ground removal
    LccpParams orgP = pclP;
    orgP.implementation = Implementation::Organized;
    std::cout << fmt::format("\nosd-speed: {} mOSD scenes, P1, beta {} deg, no ground removal, pcl and organized "
                             "alternating, median of {} runs per scene; organized with {} threads, {} cores; load {}\n",
                             scenes.size(), pclP.concavity_tolerance_deg, repeat, orgP.threads,
                             std::thread::hardware_concurrency(), loadAverage());
    if (perScene)
        std::cout << fmt::format("  {:<8} {:>7} {:>7} {:>7} | {:>7} {:>7} {:>7} {:>5} | {:>6} {:>6} {:>6} {:>6} | "
                                 "{:>6} {:>6} {:>7} {:>6} | {:>5} {:>5}\n",
                                 "scene", "pcl sv", "LCCP", "sum", "org sv", "LCCP", "sum", "x", "voxels", "normal",
                                 "seeds", "expand", "WOv p", "WOv o", "d", "p~o", "segs", "segs");
    std::vector<double> pSv, pL, pSum, oSv, oL, oSum, oVox, oNrm, oSeed, oExp, ratios, dObj, dPrt, cross;
    for (const OsdScene& s : scenes) {
        std::vector<double> psv, pl, osv, ol, vox, nrm, seed, exp;
        LccpResult firstP, firstO;
        for (int i = 0; i < repeat; ++i) {
            LccpResult rp = smx::lccp::LccpSegmenter(pclP).segment(s.cloud);
            LccpResult ro = smx::lccp::LccpSegmenter(orgP).segment(s.cloud);
            const smx::lccp::SupervoxelSet sv = smx::lccp::organizedSupervoxels(s.cloud, orgP, orgP.threads);
            psv.push_back(1000 * rp.seconds_supervoxels), pl.push_back(1000 * rp.seconds_lccp);
            osv.push_back(1000 * ro.seconds_supervoxels), ol.push_back(1000 * ro.seconds_lccp);
            vox.push_back(1000 * sv.seconds_voxels), nrm.push_back(1000 * sv.seconds_normals);
            seed.push_back(1000 * sv.seconds_seeds), exp.push_back(1000 * sv.seconds_expand);
            if (i == 0) firstP = std::move(rp), firstO = std::move(ro);
        }
        std::vector<double> psum, osum;
        for (std::size_t i = 0; i < psv.size(); ++i)
            psum.push_back(psv[i] + pl[i]), osum.push_back(osv[i] + ol[i]);
        pSv.push_back(median(psv)), pL.push_back(median(pl)), pSum.push_back(median(psum));
        oSv.push_back(median(osv)), oL.push_back(median(ol)), oSum.push_back(median(osum));
        oVox.push_back(median(vox)), oNrm.push_back(median(nrm)), oSeed.push_back(median(seed));
        oExp.push_back(median(exp));
        ratios.push_back(pSum.back() / std::max(1e-9, oSum.back()));
        const double wp = ev::evaluateSegmentation(s.objects, firstP.labels).wov;
        const double wo = ev::evaluateSegmentation(s.objects, firstO.labels).wov;
        dObj.push_back(wo - wp);
        dPrt.push_back(ev::evaluateSegmentation(s.parts, firstO.labels).wov -
                       ev::evaluateSegmentation(s.parts, firstP.labels).wov);
        cross.push_back(ev::evaluateSegmentation(firstP.labels, firstO.labels).wov);
        if (perScene)
            std::cout << fmt::format("  {:<8} {:>7.1f} {:>7.1f} {:>7.1f} | {:>7.1f} {:>7.1f} {:>7.1f} {:>5.2f} | "
                                     "{:>6.1f} {:>6.1f} {:>6.1f} {:>6.1f} | {:>6.4f} {:>6.4f} {:>+7.4f} {:>6.4f} | "
                                     "{:>5} {:>5}\n",
                                     s.name, pSv.back(), pL.back(), pSum.back(), oSv.back(), oL.back(), oSum.back(),
                                     ratios.back(), oVox.back(), oNrm.back(), oSeed.back(), oExp.back(), wp, wo,
                                     dObj.back(), cross.back(), firstP.segments.size(), firstO.segments.size());
    }
    const OsdSpeedFigures now{median(pSv),  median(pL),   median(pSum), median(oSv),   median(oL),
                              median(oSum), median(oVox), median(oNrm), median(oSeed), median(oExp)};
    const OsdSpeedFigures& b = kOsdBaseline;
    std::cout << fmt::format("  median over the scenes (ms)        {:>9} {:>9}   (baseline: {})\n", "now", "baseline",
                             kOsdBaselineNote);
    const std::vector<std::tuple<const char*, double, double>> rows{
        {"pcl supervoxels (A.1)", now.pclSv, b.pclSv},
        {"pcl LCCP (A.2-A.4, labels)", now.pclLccp, b.pclLccp},
        {"pcl supervoxels + LCCP", now.pclSum, b.pclSum},
        {"organized supervoxels (A.1)", now.orgSv, b.orgSv},
        {"  voxels + adjacency", now.orgVoxels, b.orgVoxels},
        {"  normals", now.orgNormals, b.orgNormals},
        {"  seeds", now.orgSeeds, b.orgSeeds},
        {"  expansion, refinement, output", now.orgExpand, b.orgExpand},
        {"organized LCCP (A.2-A.4, labels)", now.orgLccp, b.orgLccp},
        {"organized supervoxels + LCCP", now.orgSum, b.orgSum}};
    for (const auto& [name, v, base] : rows)
        std::cout << fmt::format("  {:<34} {:>9.1f} {:>9.1f}\n", name, v, base);
    const double ratio = now.pclSum / std::max(1e-9, now.orgSum);
    const double baseRatio = b.orgSum > 0 ? b.pclSum / b.orgSum : 0;
    std::cout << fmt::format(
        "  {:<34} {:>8.2f}x {:>8.2f}x   (median of the per-scene ratios {:.2f}x, lowest {:.2f}x)\n",
        "pcl / organized, sv + LCCP", ratio, baseRatio, median(ratios),
        *std::min_element(ratios.begin(), ratios.end()));
    auto maxAbs = [](const std::vector<double>& v) {
        double m = 0;
        for (double x : v)
            m = std::max(m, std::abs(x));
        return m;
    };
    std::cout << fmt::format("  WOv against the ground truth, organized - pcl, per scene: objects max |d| {:.4f} (mean "
                             "{:+.4f}), parts max |d| {:.4f} (mean {:+.4f}); organized against pcl's labels: lowest "
                             "{:.4f}, mean {:.4f}\n",
                             maxAbs(dObj), mean(dObj), maxAbs(dPrt), mean(dPrt),
                             *std::min_element(cross.begin(), cross.end()), mean(cross));
    std::cout << fmt::format("{} organized supervoxels + LCCP >= 3x faster than pcl's (median {:.1f} / {:.1f} ms = "
                             "{:.2f}x)\n",
                             ratio >= 3.0 ? "PASS" : "MISS", now.pclSum, now.orgSum, ratio);
    std::cout << fmt::format("{} organized supervoxels + LCCP <= 120 ms a scene (median {:.1f} ms; load {})\n",
                             now.orgSum <= 120 ? "PASS" : "MISS", now.orgSum, loadAverage());
    std::cout << fmt::format("{} WOv against the ground truth within 0.005 of pcl's on every scene (objects {:.4f}, "
                             "parts {:.4f})\n",
                             std::max(maxAbs(dObj), maxAbs(dPrt)) <= 0.005 ? "PASS" : "MISS", maxAbs(dObj),
                             maxAbs(dPrt));
}

// ---- implementations: organized against PCL's (issue 10) -----------------------------------------------

void implementationsSection(const std::vector<Input>& inputs, int repeat)
{
    LccpParams pclParams = LccpParams::preset(smx::lccp::Preset::P1);
    pclParams.remove_ground_plane = true;
    LccpParams orgParams = pclParams;
    orgParams.implementation = Implementation::Organized;
    std::cout << fmt::format("smx_bench_segmentation: {} clouds, P1 with ground-plane removal, median of {} runs each "
                             "(alternating); organized with {} threads, {} cores\n",
                             inputs.size(), repeat, orgParams.threads, std::thread::hardware_concurrency());
    std::cout << fmt::format("\n  {:<22} {:>8} {:>8} {:>6} | {:>8} {:>8} {:>6} | {:>6} | {:>9} {:>9}\n", "cloud",
                             "PCL ms", "org ms", "x", "PCL sv+L", "org sv+L", "x", "WOv", "segs PCL", "segs org");
    double minRatio = 1e9, minRatioTotal = 1e9, minWov = 1e9;
    Measures mPcl, mOrg;
    for (const Input& in : inputs) {
        Timed a, b;
        for (int i = 0; i < repeat; ++i) {
            runOnce(in.cloud, pclParams, a);
            runOnce(in.cloud, orgParams, b);
        }
        const double ratio = median(a.svLccp) / std::max(1e-9, median(b.svLccp));
        const double ratioTotal = median(a.total) / std::max(1e-9, median(b.total));
        const double wov = ev::evaluateSegmentation(a.first.labels, b.first.labels).wov;
        minRatio = std::min(minRatio, ratio);
        minRatioTotal = std::min(minRatioTotal, ratioTotal);
        minWov = std::min(minWov, wov);
        std::cout << fmt::format(
            "  {:<22} {:>8.1f} {:>8.1f} {:>6.2f} | {:>8.1f} {:>8.1f} {:>6.2f} | {:>6.3f} | {:>9} {:>9}\n", in.name,
            median(a.total), median(b.total), ratioTotal, median(a.svLccp), median(b.svLccp), ratio, wov,
            a.first.segments.size(), b.first.segments.size());
        if (in.truth) {
            mPcl.add(ev::evaluateSegmentation(*in.truth, a.first.labels));
            mOrg.add(ev::evaluateSegmentation(*in.truth, b.first.labels));
        }
    }
    if (!mPcl.wov.empty()) {
        std::cout << fmt::format("\n  segmentation measures against the simulator's ground truth (appendix B), mean of "
                                 "{} simulated clouds:\n",
                                 mPcl.wov.size());
        std::cout << fmt::format("  {:<10} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "", "WOv", "fp", "fn", "F_os",
                                 "F_us", "segs");
        for (const auto& [name, m] : {std::pair<const char*, const Measures*>{"PCL", &mPcl}, {"organized", &mOrg}})
            std::cout << fmt::format("  {:<10} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.3f} {:>6.1f}\n", name,
                                     mean(m->wov), mean(m->fp), mean(m->fn), mean(m->fos), mean(m->fus), mean(m->segs));
        std::cout << "  (push verification measures: smx_eval push-verification --lccp-implementation pcl|organized)\n";
    }
    std::cout << "\n";
    std::cout << fmt::format("{} supervoxels + LCCP >= 2x faster than PCL's on every cloud (lowest {:.2f}x; whole "
                             "segment() call with the shared ground removal: lowest {:.2f}x)\n",
                             minRatio >= 2.0 ? "PASS" : "MISS", minRatio, minRatioTotal);
    std::cout << fmt::format("{} weighted overlap with PCL's labels >= 0.95 on every cloud (lowest {:.3f})\n",
                             minWov >= 0.95 ? "PASS" : "MISS", minWov);
    if (!mPcl.wov.empty()) {
        const bool noWorse = mean(mOrg.wov) >= mean(mPcl.wov) - 0.005 && mean(mOrg.fus) <= mean(mPcl.fus) + 0.005 &&
                             mean(mOrg.fos) <= mean(mPcl.fos) + 0.005;
        std::cout << fmt::format("{} segmentation measures of the simulated scenes no worse (WOv, F_os, F_us within "
                                 "0.005 of PCL's)\n",
                                 noWorse ? "PASS" : "MISS");
    }
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx_bench_segmentation: organized supervoxels + LCCP against PCL's, on the real clouds and the "
                 "simulated scenes; the sampled ground fit; the room-scale cloud; the mOSD scenes"};
    int repeat = 11, seeds = 1;
    std::string dataDir = SMX_DATA_DIR, scenes = std::string(SMX_SOURCE_DIR) + "/config/scenes/*.yaml";
    std::vector<std::string> sections{"implementations", "ground", "room"};
    std::string osd, osdImplementation = "organized", picture = "/tmp/room_segments.png", room;
    bool perScene = false;
    app.add_option("--repeat", repeat, "timed runs per cloud and implementation (median)")->check(CLI::Range(1, 1000));
    app.add_option("--seeds", seeds, "noise seeds per simulated scene")->check(CLI::Range(1, 100));
    app.add_option("--scenes", scenes, "glob of scene files")->capture_default_str();
    app.add_option("--data", dataDir, "the shared data folder")->capture_default_str();
    app.add_option("--sections", sections,
                   "implementations, ground, room, osd, osd-speed (osd and osd-speed need --osd; --osd alone adds osd "
                   "unless osd-speed is asked for)")
        ->delimiter(',')
        ->capture_default_str();
    app.add_option("--room", room, "the room-scale cloud (default: <data>/pcl/five_people.pcd)");
    app.add_option("--picture", picture, "where the room picture goes ('' for none)")->capture_default_str();
    app.add_option("--osd", osd,
                   "a folder of mOSD learn*.pcd scenes (development measure; adds the osd section, and the scenes "
                   "to the ground section)");
    app.add_option("--osd-implementation", osdImplementation, "pcl or organized")->capture_default_str();
    app.add_flag("--per-scene", perScene, "osd-speed: a row per scene");
    CLI11_PARSE(app, argc, argv);
    const std::set<std::string> want(sections.begin(), sections.end());
    if (room.empty()) room = dataDir + "/pcl/five_people.pcd";

    std::vector<Input> inputs;
    if (want.count("implementations") || want.count("ground")) {
        Input milk;
        milk.name = "milk_cartoon (real)";
        if (loadPcd(dataDir + "/pcl/milk_cartoon_all_small_clorox.pcd", milk.cloud)) inputs.push_back(std::move(milk));
        const std::vector<std::string> files = globFiles(scenes);
        if (files.empty()) std::cout << "WARN: no scene file matches " << scenes << "\n";
        for (const std::string& f : files)
            for (int s = 1; s <= seeds; ++s)
                inputs.push_back(renderScene(f, uint64_t(s)));
    }
    if (want.count("implementations")) implementationsSection(inputs, repeat);
    if (want.count("ground")) {
        Input people;
        people.name = "five_people (real)";
        if (loadPcd(room, people.cloud)) inputs.insert(inputs.begin(), std::move(people));
        std::vector<Input> withOsd = inputs; // the mOSD scenes too, when given (development measure)
        if (!osd.empty())
            for (OsdScene& scene : loadOsd(osd))
                withOsd.push_back(Input{"mOSD " + scene.name, std::move(scene.cloud), std::nullopt});
        groundSection(withOsd, repeat);
    }
    if (want.count("room")) roomSection(room, repeat, picture);
    if (want.count("osd-speed")) {
        if (osd.empty())
            std::cout << "WARN: the osd-speed section needs --osd DIR\n";
        else
            osdSpeedSection(loadOsd(osd), repeat, perScene);
    }
    if (want.count("osd") || (!osd.empty() && !want.count("osd-speed"))) {
        if (osd.empty())
            std::cout << "WARN: the osd section needs --osd DIR\n";
        else
            osdSection(osd, osdImplementation);
    }
    return 0;
}
