#include "lccp_osd.h"

#include "common.h"
#include "push_verification.h"  // kOk, kFailure, kBadInput

#include <smx/evaluator/osd.h>
#include <smx/pcd_provider/pcd_files.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace smx::eval {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

struct RunSpec
{
    std::string name;            // folder under <out>/runs
    std::string implementation;  // pcl | organized
    std::string preset;          // P1 | P2
    double beta = 10;
    bool pictures = false;
};

// One scene's measures in one run.
struct SceneResult
{
    std::string scene;
    std::string category;
    Json objects, parts;
    double total_ms = NAN;
};

struct RunResult
{
    RunSpec spec;
    std::vector<SceneResult> scenes;  // in the order scored
    std::string problem;              // empty when every scene was scored
    double seconds = 0;
};

// The repository's scenario, every run's flow (PcdProvider -> LccpSegmenter -> SegmentationEvaluator).
const char* const kScenario = SMX_SOURCE_DIR "/scenarios/lccp_osd.yaml";

// Its settings for one run: the scenes, the run's segmentation (Table II's preset at a table top's
// scale: the paper's parameters), and the evaluator's folder.
std::vector<std::string> overrides(const RunSpec& r, const std::string& dataPath, const fs::path& runDir)
{
    return {"dataset.path=" + dataPath,
            "segmenter.scale=table",
            "segmenter.preset=" + r.preset,
            fmt::format("segmenter.concavity_tolerance_deg={}", r.beta),
            "segmenter.implementation=" + r.implementation,
            "evaluator.output_dir=" + runDir.string(),
            std::string("evaluator.pictures_per_frame=") + (r.pictures ? "true" : "false")};
}

fs::path siblingSmx()
{
    std::error_code ec;
    return fs::read_symlink("/proc/self/exe", ec).parent_path() / "smx";
}

// `smx run <scenario> --domain D --set ...`, output into `log`; the exit status, or nullopt after
// `timeout` (then stopped with SIGINT, killed 15 s later).
std::optional<int> runSmx(const std::string& scenario, const std::vector<std::string>& sets, const fs::path& log,
                          int domain, std::chrono::seconds timeout)
{
    const std::string smx = siblingSmx().string();
    std::vector<std::string> args = {smx, "run", scenario, "--domain", std::to_string(domain)};
    for (const std::string& v : sets) args.insert(args.end(), {"--set", v});
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
            dup2(fd, 1);
            dup2(fd, 2);
            close(fd);
        }
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        execv(smx.c_str(), argv.data());
        _exit(127);
    }
    const auto until = std::chrono::steady_clock::now() + timeout;
    bool interrupted = false;
    while (true) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) {
            if (interrupted) return std::nullopt;
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        const auto now = std::chrono::steady_clock::now();
        if (!interrupted && now > until) {
            kill(pid, SIGINT);
            interrupted = true;
        } else if (interrupted && now > until + std::chrono::seconds(15)) {
            kill(pid, SIGKILL);
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
}

RunResult run(const RunSpec& spec, const std::string& dataPath, size_t sceneCount, const fs::path& out, int domain)
{
    RunResult r;
    r.spec = spec;
    const fs::path dir = out / "runs" / spec.name;
    std::error_code ec;
    fs::remove_all(dir, ec);
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("cannot create " + dir.string() + ": " + ec.message());
    const auto t0 = std::chrono::steady_clock::now();
    const auto status = runSmx(kScenario, overrides(spec, dataPath, dir), dir / "run.log", domain,
                               std::chrono::seconds(60 + 30 * static_cast<long>(sceneCount)));
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!status) {
        r.problem = fmt::format("did not end within its time; see {}", (dir / "run.log").string());
    } else if (*status != 0) {
        r.problem = fmt::format("smx run exited with {}; see {}", *status, (dir / "run.log").string());
    }
    std::ifstream in(dir / "report.json");
    Json report;
    try {
        if (in) in >> report;
    } catch (const std::exception& e) {
        r.problem += (r.problem.empty() ? "" : "; ") + std::string("report.json: ") + e.what();
    }
    for (const Json& f : report.value("frames", Json::array())) {
        SceneResult s;
        s.scene = f.value("frame", "");
        s.category = evaluator::osdCategory(s.scene);
        s.objects = f.value("objects", Json::object());
        s.parts = f.value("parts", Json::object());
        if (f.contains("time")) s.total_ms = f["time"].value("total_ms", NAN);
        r.scenes.push_back(std::move(s));
    }
    if (r.scenes.size() != sceneCount)
        r.problem += fmt::format("{}{} of {} scenes scored (see {})", r.problem.empty() ? "" : "; ", r.scenes.size(),
                                 sceneCount, (dir / "run.log").string());
    return r;
}

struct Stat
{
    size_t n = 0;
    double mean = 0, sd = 0;
};

Stat stat(const std::vector<double>& v)
{
    Stat s;
    s.n = v.size();
    if (v.empty()) return s;
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
    double ss = 0;
    for (double x : v) ss += (x - s.mean) * (x - s.mean);
    s.sd = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0;  // sample SD
    return s;
}

// The median of the values that are not NaN; NaN when there are none.
double medianOfNumbers(std::vector<double> v)
{
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
    return v.empty() ? NAN : median(std::move(v));
}

const std::vector<std::string> kMeasures = {"wov", "tp", "fp", "fn", "f_os", "f_us"};

// Table I's row: mean and SD of each measure over the scenes of `category` ("" = all).
Json row(const RunResult& r, bool parts, const std::string& category)
{
    Json j;
    size_t n = 0;
    for (const std::string& m : kMeasures) {
        std::vector<double> v;
        for (const SceneResult& s : r.scenes) {
            if (!category.empty() && s.category != category) continue;
            const Json& g = parts ? s.parts : s.objects;
            if (g.contains(m) && g.value("defined", true)) v.push_back(g[m].get<double>());
        }
        const Stat st = stat(v);
        n = st.n;
        j[m] = {{"mean", st.mean}, {"sd", st.sd}};
    }
    j["scenes"] = n;
    return j;
}

void printTable(const RunResult& r, bool parts, Json& out)
{
    std::cout << fmt::format("\nTable I, {} ground truth ({}), {} β {:g}°, {} supervoxels:\n",
                             parts ? "parts" : "objects", parts ? "every label" : "label / 10", r.spec.preset,
                             r.spec.beta, r.spec.implementation)
              << fmt::format("  {:<14} {:>6}  {:>13}  {:>13}  {:>13}  {:>13}  {:>6}  {:>6}\n", "category", "scenes",
                             "WOv", "tp", "fp", "fn", "F_os", "F_us");
    std::vector<std::string> cats;
    for (const std::string& c : evaluator::osdCategories())
        for (const SceneResult& s : r.scenes)
            if (s.category == c) {
                cats.push_back(c);
                break;
            }
    cats.push_back("");
    for (const std::string& c : cats) {
        const Json j = row(r, parts, c);
        out[c.empty() ? "all" : c] = j;
        if (j["scenes"].get<size_t>() == 0) continue;
        auto ms = [&](const char* m) {
            return fmt::format("{:.3f} ± {:.3f}", j[m]["mean"].get<double>(), j[m]["sd"].get<double>());
        };
        std::cout << fmt::format("  {:<14} {:>6}  {:>13}  {:>13}  {:>13}  {:>13}  {:>6.3f}  {:>6.3f}\n",
                                 c.empty() ? "all" : c, j["scenes"].get<size_t>(), ms("wov"), ms("tp"), ms("fp"),
                                 ms("fn"), j["f_os"]["mean"].get<double>(), j["f_us"]["mean"].get<double>());
    }
}

// Fig. 4: the objects measures over beta_Thresh, one panel per preset.
void writeFig4(const std::map<std::string, std::vector<std::pair<double, Json>>>& sweep, const fs::path& file)
{
    const int pw = 520, ph = 360, left = 50, top = 30, bottom = 40, right = 20;
    cv::Mat img(ph, pw * static_cast<int>(std::max<size_t>(1, sweep.size())), CV_8UC3, cv::Scalar(255, 255, 255));
    const std::vector<std::pair<std::string, cv::Scalar>> lines = {{"wov", {40, 40, 200}},   {"fp", {40, 160, 40}},
                                                                   {"fn", {200, 80, 40}},    {"f_os", {160, 40, 160}},
                                                                   {"f_us", {40, 160, 200}}};
    int panel = 0;
    for (const auto& [preset, points] : sweep) {
        const int x0 = panel++ * pw;
        auto at = [&](double beta, double v) {
            v = std::clamp(v, 0.0, 1.0);  // F_us passes 1 (points wrongly joined, per object point): clipped
            return cv::Point(x0 + left + static_cast<int>((pw - left - right) * beta / 180.0),
                             top + static_cast<int>((ph - top - bottom) * (1.0 - v)));
        };
        for (int k = 0; k <= 10; ++k) {
            cv::line(img, at(0, k / 10.0), at(180, k / 10.0), cv::Scalar(230, 230, 230), 1);
            cv::putText(img, fmt::format("{:.1f}", k / 10.0), at(0, k / 10.0) + cv::Point(-34, 4),
                        cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(80, 80, 80), 1);
        }
        for (int b = 0; b <= 180; b += 30)
            cv::putText(img, fmt::format("{}", b), at(b, 0) + cv::Point(-8, 16), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                        cv::Scalar(80, 80, 80), 1);
        cv::putText(img, preset + ": objects measures over beta_Thresh (deg)", cv::Point(x0 + left, 18),
                    cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1);
        int legend = 0;
        for (const auto& [m, colour] : lines) {
            for (size_t i = 1; i < points.size(); ++i)
                cv::line(img, at(points[i - 1].first, points[i - 1].second[m]["mean"].get<double>()),
                         at(points[i].first, points[i].second[m]["mean"].get<double>()), colour, 2, cv::LINE_AA);
            const cv::Point l(x0 + pw - 130, top + 14 + 16 * legend++);
            cv::line(img, l, l + cv::Point(20, 0), colour, 2);
            cv::putText(img, m == "wov" ? "WOv" : m == "f_us" ? "F_us (to 1)" : m == "f_os" ? "F_os" : m,
                        l + cv::Point(26, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, colour, 1);
        }
    }
    cv::imwrite(file.string(), img);
}

}  // namespace

int runLccpOsd(const LccpOsdOptions& o)
{
    std::vector<std::string> files;  // as the PcdProvider of the runs lists them
    try {
        files = pcd_provider::listPcdFiles(o.dir);
    } catch (const std::exception& e) {
        std::cerr << "smx eval lccp-osd: " << e.what() << " (a folder of mOSD scenes or a glob)\n";
        return kBadInput;
    }
    std::error_code ec;
    const std::string dataPath = fs::absolute(o.dir, ec).string();
    const fs::path out = fs::absolute(o.out, ec);
    fs::create_directories(out, ec);
    if (ec) {
        std::cerr << "smx eval lccp-osd: cannot create " << out << ": " << ec.message() << "\n";
        return kBadInput;
    }
    if (!fs::exists(siblingSmx())) {
        std::cerr << "smx eval lccp-osd: " << siblingSmx() << " not found (smx_eval runs the smx beside it)\n";
        return kFailure;
    }
    const int domain = o.domain >= 0 ? o.domain : 150 + static_cast<int>(getpid() % 80);
    size_t categorized = 0;
    for (const std::string& f : files) categorized += !evaluator::osdCategory(f).empty();

    std::vector<RunSpec> table, sweep;
    for (const std::string& impl : o.implementations)
        for (const std::string& p : o.presets)
            table.push_back({fmt::format("table_{}_{}", impl, p), impl, p, o.beta, o.pictures && table.empty()});
    if (o.beta_step > 0)
        for (const std::string& p : o.presets)
            for (double b = 0; b <= 180 + 1e-9; b += o.beta_step)
                sweep.push_back({fmt::format("sweep_{}_{}_b{:g}", o.sweep_implementation, p, b), o.sweep_implementation,
                                 p, b, false});
    std::cerr << fmt::format("smx eval lccp-osd: {} scenes ({} of OSD's categories) in {}; {} runs of smx run "
                             "(domain {}), out {}\n",
                             files.size(), categorized, o.dir, table.size() + sweep.size(), domain, out.string());
    const bool tty = isatty(2);
    size_t done = 0;
    const size_t total = table.size() + sweep.size();
    std::vector<RunResult> tableRuns, sweepRuns;
    std::string problems;
    for (const RunSpec& s : table) {
        progress(tty, done++, total, s.name);
        tableRuns.push_back(run(s, dataPath, files.size(), out, domain));
        if (!tableRuns.back().problem.empty()) problems += "\n  " + s.name + ": " + tableRuns.back().problem;
    }
    for (const RunSpec& s : sweep) {
        progress(tty, done++, total, s.name);
        sweepRuns.push_back(run(s, dataPath, files.size(), out, domain));
        if (!sweepRuns.back().problem.empty()) problems += "\n  " + s.name + ": " + sweepRuns.back().problem;
    }
    progress(tty, total, total, "done");

    Json report;
    report["data"] = dataPath;
    report["scenes"] = files.size();
    report["beta"] = o.beta;
    for (const RunResult& r : tableRuns) {
        Json j;
        j["implementation"] = r.spec.implementation;
        j["preset"] = r.spec.preset;
        j["beta"] = r.spec.beta;
        j["seconds"] = r.seconds;
        printTable(r, false, j["objects"]);
        printTable(r, true, j["parts"]);
        std::vector<double> ms;
        Json perScene = Json::array();
        for (const SceneResult& s : r.scenes) {
            ms.push_back(s.total_ms);
            perScene.push_back({{"scene", s.scene}, {"category", s.category}, {"objects", s.objects},
                                {"parts", s.parts}, {"total_ms", s.total_ms}});
        }
        j["median_ms"] = medianOfNumbers(ms);
        j["per_scene"] = perScene;
        if (!r.problem.empty()) j["problem"] = r.problem;
        report["table"].push_back(j);
    }
    // The implementations side by side: time per scene, and the same labels (WOv per scene).
    std::cout << "\nTime per scene (supervoxels + LCCP, median) and WOv per scene against the first implementation:\n";
    for (const std::string& p : o.presets) {
        const RunResult* ref = nullptr;
        for (const RunResult& r : tableRuns) {
            if (r.spec.preset != p) continue;
            std::vector<double> ms;
            for (const SceneResult& s : r.scenes) ms.push_back(s.total_ms);
            const double med = medianOfNumbers(ms);
            if (!ref) {
                ref = &r;
                std::cout << fmt::format("  {} {:<10} {:7.1f} ms\n", p, r.spec.implementation, med);
                continue;
            }
            std::vector<double> refMs;
            for (const SceneResult& s : ref->scenes) refMs.push_back(s.total_ms);
            double maxDiff = 0;
            size_t paired = 0;
            for (const SceneResult& s : r.scenes)
                for (const SceneResult& t : ref->scenes)
                    if (s.scene == t.scene && s.objects.contains("wov") && t.objects.contains("wov")) {
                        maxDiff = std::max(maxDiff, std::abs(s.objects["wov"].get<double>() - t.objects["wov"].get<double>()));
                        ++paired;
                    }
            const double speedup = medianOfNumbers(refMs) / med;
            std::cout << fmt::format("  {} {:<10} {:7.1f} ms: {:.2f}x {}; WOv (objects) within {:.4f} of {} on {} "
                                     "scenes\n",
                                     p, r.spec.implementation, med, speedup >= 1 ? speedup : 1 / speedup,
                                     speedup >= 1 ? "faster" : "slower", maxDiff, ref->spec.implementation, paired);
            report["comparison"].push_back({{"preset", p},
                                            {"reference", ref->spec.implementation},
                                            {"implementation", r.spec.implementation},
                                            {"reference_median_ms", medianOfNumbers(refMs)},
                                            {"median_ms", med},
                                            {"speedup", speedup},
                                            {"max_wov_difference", maxDiff},
                                            {"scenes", paired}});
        }
    }
    if (!sweepRuns.empty()) {
        std::map<std::string, std::vector<std::pair<double, Json>>> curves;
        std::cout << fmt::format("\nFig. 4 ({} supervoxels), objects ground truth, mean over {} scenes:\n",
                                 o.sweep_implementation, files.size())
                  << fmt::format("  {:<6} {:>6}  {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}\n", "preset", "β", "WOv", "tp",
                                 "fp", "fn", "F_os", "F_us");
        for (const RunResult& r : sweepRuns) {
            const Json j = row(r, false, "");
            curves[r.spec.preset].push_back({r.spec.beta, j});
            std::cout << fmt::format("  {:<6} {:>6g}  {:6.3f} {:6.3f} {:6.3f} {:6.3f} {:6.3f} {:6.3f}\n", r.spec.preset,
                                     r.spec.beta, j["wov"]["mean"].get<double>(), j["tp"]["mean"].get<double>(),
                                     j["fp"]["mean"].get<double>(), j["fn"]["mean"].get<double>(),
                                     j["f_os"]["mean"].get<double>(), j["f_us"]["mean"].get<double>());
            report["fig4"].push_back({{"preset", r.spec.preset}, {"beta", r.spec.beta}, {"objects", j},
                                      {"parts", row(r, true, "")}});
        }
        writeFig4(curves, out / "fig4.png");
        std::cout << "Fig. 4: " << (out / "fig4.png").string() << "\n";
    }
    if (!problems.empty()) report["problems"] = problems;
    std::ofstream(out / "report.json") << report.dump(2) << "\n";
    std::cout << "report: " << (out / "report.json").string() << "\n";
    if (!problems.empty()) {
        std::cerr << "smx eval lccp-osd: runs with problems:" << problems << "\n";
        return kFailure;
    }
    return kOk;
}

}  // namespace smx::eval
