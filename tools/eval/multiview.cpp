#include "multiview.h"

#include "common.h"
#include "push_verification.h"

#include <smx/datasets/multiview.h>
#include <smx/multiview/forest.h>
#include <smx/multiview/model.h>
#include <smx/multiview/recognizer.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>

namespace smx::eval {

namespace {

using namespace smx::multiview;
using namespace smx::datasets;

// One rendered sample, described every way the experiments need: per calibration (0 off, 1 on) the
// signatures of views {0}, {0, 1} and {0, 1, 2}.
struct Described
{
    int object = 0;
    int lighting = 0;
    bool ok[2][3] = {{false, false, false}, {false, false, false}};
    Signature signature[2][3];
    std::vector<Textlet> textlets; // calibrated, three views (for the model's instances)
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity();
    int index = 0;
};

// The recognizer's model from the described samples: the forest on the calibrated three-view combined
// signatures of the standard and bright light (the dark light left for testing, as the scenario shows it).
void writeModel(const std::vector<Described>& data, int objects, const MultiviewOptions& o)
{
    RecognitionModel m;
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    for (const Described& d : data) {
        if (d.lighting == 1 || !d.ok[1][2]) continue;
        x.push_back(d.signature[1][2].features(Cue::Combined));
        y.push_back(d.object);
        if (d.index < o.model_instances) m.instances.push_back({d.object, d.textlets, d.signature[1][2], d.pose});
    }
    ObjectForestParams fp;
    fp.seed = 1;
    m.forest.train(x, y, fp);
    for (int i = 0; i < objects; ++i) {
        m.objects.push_back(catalogue()[static_cast<size_t>(i)].name);
        m.centres.push_back(objectCentre(catalogue()[static_cast<size_t>(i)]).cast<float>());
    }
    m.provenance = fmt::format("smx eval multiview --write-model: {} objects, standard and bright light, {} poses each; {} instances per "
                               "object and lighting; forest seed 1",
                               objects, o.samples, o.model_instances);
    saveModel(o.write_model, m);
    fmt::print("model: {} objects, forest of {} trees on {} samples, {} instances -> {} ({} bytes)\n", objects, m.forest.treeCount(), x.size(),
               m.instances.size(), o.write_model, std::filesystem::file_size(o.write_model));
}

struct Split
{
    std::vector<const Described*> train, test;
};

struct Result
{
    double accuracy = 0, top4 = 0, rejected = 0, accepted_accuracy = 0;
};

// Trains on `per_object` samples of each object from the training lightings (drawn by seed), tests on
// the third lighting.
Result run(const std::vector<Described>& data, int test_lighting, unsigned seed, int per_object, Cue cue, int calib,
           int views, int objects)
{
    std::mt19937 rng(seed * 7919u + static_cast<unsigned>(test_lighting));
    std::vector<std::vector<const Described*>> by_object(static_cast<size_t>(objects));
    std::vector<const Described*> test;
    for (const Described& d : data) {
        if (!d.ok[calib][views - 1]) continue;
        if (d.lighting == test_lighting)
            test.push_back(&d);
        else
            by_object[static_cast<size_t>(d.object)].push_back(&d);
    }
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    for (auto& list : by_object) {
        std::shuffle(list.begin(), list.end(), rng);
        for (size_t k = 0; k < list.size() && static_cast<int>(k) < per_object; ++k) {
            x.push_back(list[k]->signature[calib][views - 1].features(cue));
            y.push_back(list[k]->object);
        }
    }
    ObjectForestParams fp;
    fp.seed = seed;
    ObjectForest forest;
    forest.train(x, y, fp);
    Result r;
    int ok = 0, top4 = 0, rejected = 0, accepted_ok = 0;
    for (const Described* d : test) {
        const Prediction p = forest.predict(d->signature[calib][views - 1].features(cue));
        ok += p.label == d->object ? 1 : 0;
        for (size_t k = 0; k < p.ranked.size() && k < 4; ++k)
            top4 += p.ranked[k].first == d->object ? 1 : 0;
        if (p.confidence < 0.25f) { // section III-H's confidence; below 0.25: unknown
            ++rejected;
        } else {
            accepted_ok += p.label == d->object ? 1 : 0;
        }
    }
    const double n = std::max<size_t>(1, test.size());
    r.accuracy = ok / n;
    r.top4 = top4 / n;
    r.rejected = rejected / n;
    r.accepted_accuracy = test.size() > static_cast<size_t>(rejected) ? double(accepted_ok) / double(test.size() - static_cast<size_t>(rejected)) : 0;
    return r;
}

struct Stat
{
    double mean = 0, sd = 0;
};

Stat stat(const std::vector<double>& v)
{
    Stat s;
    if (v.empty()) return s;
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    for (double x : v)
        s.sd += (x - s.mean) * (x - s.mean);
    s.sd = std::sqrt(s.sd / double(v.size()));
    return s;
}

void plotLearning(const std::vector<int>& sizes, const std::vector<std::vector<Stat>>& curves, const std::string& file)
{
    const int w = 560, h = 380, left = 50, bottom = 40, top = 30, right = 20;
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    const double xmax = sizes.back();
    const auto at = [&](double x, double y) {
        return cv::Point(int(left + (w - left - right) * x / xmax), int(h - bottom - (h - bottom - top) * y));
    };
    for (int k = 0; k <= 10; k += 2) {
        cv::line(img, at(0, k / 10.0), at(xmax, k / 10.0), cv::Scalar(230, 230, 230), 1);
        cv::putText(img, fmt::format("{:.1f}", k / 10.0), at(0, k / 10.0) + cv::Point(-32, 4), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                    cv::Scalar(0, 0, 0));
    }
    for (int s : sizes)
        cv::putText(img, std::to_string(s), at(s, 0) + cv::Point(-4, 16), cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    cv::rectangle(img, at(0, 1), at(xmax, 0), cv::Scalar(0, 0, 0), 1);
    cv::putText(img, "training samples per object", {w / 2 - 90, h - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    cv::putText(img, "accuracy (combined, calibrated)", {left, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    const cv::Scalar colours[3] = {cv::Scalar(20, 140, 230), cv::Scalar(60, 160, 60), cv::Scalar(200, 60, 20)};
    for (size_t v = 0; v < curves.size(); ++v) {
        for (size_t i = 0; i < sizes.size(); ++i) {
            const cv::Point p = at(sizes[i], curves[v][i].mean);
            cv::circle(img, p, 3, colours[v], cv::FILLED);
            if (i > 0) cv::line(img, at(sizes[i - 1], curves[v][i - 1].mean), p, colours[v], 2);
        }
        const cv::Point l = at(0.55 * xmax, 0.3) + cv::Point(0, 18 * int(v));
        cv::line(img, l, l + cv::Point(24, 0), colours[v], 3);
        cv::putText(img, fmt::format("{} view{}", v + 1, v ? "s" : ""), l + cv::Point(30, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                    cv::Scalar(0, 0, 0));
    }
    cv::imwrite(file, img);
}

void plotCues(const std::vector<std::pair<std::string, Stat>>& bars, const std::string& file)
{
    const int w = 560, h = 340, left = 50, bottom = 60, top = 30;
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    const int bw = (w - left - 20) / int(bars.size());
    for (int k = 0; k <= 10; k += 2) {
        const int y = int(h - bottom - (h - bottom - top) * k / 10.0);
        cv::line(img, {left, y}, {w - 20, y}, cv::Scalar(230, 230, 230), 1);
        cv::putText(img, fmt::format("{:.1f}", k / 10.0), {left - 32, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    }
    for (size_t i = 0; i < bars.size(); ++i) {
        const int x = left + int(i) * bw + 6, y = int(h - bottom - (h - bottom - top) * bars[i].second.mean);
        const bool calibrated = bars[i].first.find("calibrated") != std::string::npos && bars[i].first.find("not") == std::string::npos;
        cv::rectangle(img, {x, y}, {x + bw - 12, h - bottom}, calibrated ? cv::Scalar(200, 60, 20) : cv::Scalar(20, 140, 230), cv::FILLED);
        cv::putText(img, fmt::format("{:.2f}", bars[i].second.mean), {x, y - 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
        const std::string label = bars[i].first.substr(0, bars[i].first.find(','));
        cv::putText(img, label, {x, h - bottom + 14 + 12 * int(i % 2)}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0));
    }
    cv::putText(img, "accuracy, 3 views (blue: calibrated, orange: not)", {left, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                cv::Scalar(0, 0, 0));
    cv::imwrite(file, img);
}

} // namespace

int runMultiview(const MultiviewOptions& o)
{
    const int objects = std::min<int>(o.objects, static_cast<int>(catalogue().size()));
    if (objects < 2 || o.samples < 1 || o.seeds < 1) {
        std::cerr << "smx eval multiview: --objects must be 2 or more, --samples and --seeds 1 or more\n";
        return kBadInput;
    }
    if (o.model_only && o.write_model.empty()) {
        std::cerr << "smx eval multiview: --model-only needs --write-model FILE\n";
        return kBadInput;
    }
    const bool tty = ::isatty(2) != 0;
    const Rig rig = makeRig();
    std::vector<Described> data;
    RecognitionParams calibrated, raw;
    raw.calibrate = false;
    const size_t total = static_cast<size_t>(objects) * 3 * static_cast<size_t>(o.samples);
    size_t failed_views = 0;
    for (int obj = 0; obj < objects; ++obj)
        for (int l = 0; l < 3; ++l)
            for (int i = 0; i < o.samples; ++i) {
                progress(tty, data.size(), total, "samples rendered and described");
                const datasets::Sample s = renderSample(catalogue()[static_cast<size_t>(obj)], kLightings[static_cast<size_t>(l)], i, rig);
                Described d;
                d.object = obj;
                d.lighting = l;
                d.index = i;
                d.pose = s.pose.cast<float>();
                for (int c = 0; c < 2; ++c) {
                    std::vector<ViewTextlets> parts;
                    for (size_t k = 0; k < 3; ++k) {
                        parts.push_back(describeView(viewInput(s.views[k]), k, c ? calibrated : raw));
                        if (c == 1 && parts.back().report.state != ViewState::Ok) ++failed_views;
                        const Description m = mergeViews(parts, c ? calibrated : raw);
                        d.ok[c][k] = m.ok;
                        if (m.ok) d.signature[c][k] = m.signature;
                        if (m.ok && c == 1 && k == 2 && !o.write_model.empty()) d.textlets = m.textlets;
                    }
                }
                data.push_back(std::move(d));
            }
    progress(tty, total, total, "samples rendered and described");
    if (!o.write_model.empty()) writeModel(data, objects, o);
    if (o.model_only) return kOk;
    std::filesystem::create_directories(o.out);
    nlohmann::json report = {{"objects", objects}, {"samples_per_lighting", o.samples}, {"seeds", o.seeds},
                             {"views_not_ok", failed_views}};
    const int per_object = 2 * o.samples; // every training sample of the two training lightings
    const auto protocol = [&](int n, Cue cue, int calib, int views) {
        std::vector<double> acc, top4, rejected, accepted;
        for (int test = 0; test < 3; ++test)
            for (int seed = 1; seed <= o.seeds; ++seed) {
                const Result r = run(data, test, static_cast<unsigned>(seed), n, cue, calib, views, objects);
                acc.push_back(r.accuracy);
                top4.push_back(r.top4);
                rejected.push_back(r.rejected);
                accepted.push_back(r.accepted_accuracy);
            }
        return std::array<Stat, 4>{stat(acc), stat(top4), stat(rejected), stat(accepted)};
    };
    fmt::print("{} objects x 3 lightings x {} poses; trained on two lightings, tested on the third, {} seed{} each "
               "(mean +- sd of {} runs)\n\n",
               objects, o.samples, o.seeds, o.seeds == 1 ? "" : "s", 3 * o.seeds);
    fmt::print("accuracy by cue, 3 views, {} training samples per object (the paper: shape 0.81, colour 0.74, "
               "combined 0.94)\n",
               per_object);
    fmt::print("  {:<10} {:>18} {:>18}\n", "cue", "calibrated", "not calibrated");
    std::vector<std::pair<std::string, Stat>> bars;
    nlohmann::json cues = nlohmann::json::object();
    for (Cue cue : {Cue::Shape, Cue::Color, Cue::Combined}) {
        const auto on = protocol(per_object, cue, 1, 3), off = protocol(per_object, cue, 0, 3);
        fmt::print("  {:<10} {:>11.3f} +- {:.3f} {:>11.3f} +- {:.3f}\n", cueName(cue), on[0].mean, on[0].sd, off[0].mean, off[0].sd);
        bars.push_back({fmt::format("{}, calibrated", cueName(cue)), on[0]});
        bars.push_back({fmt::format("{}, not calibrated", cueName(cue)), off[0]});
        cues[cueName(cue)] = {{"calibrated", on[0].mean}, {"calibrated_sd", on[0].sd}, {"not_calibrated", off[0].mean},
                              {"not_calibrated_sd", off[0].sd}};
        if (cue == Cue::Combined) {
            fmt::print("\ncombined, calibrated, 3 views: top-4 accuracy {:.3f} +- {:.3f}; confidence below 0.25 (unknown): "
                       "{:.3f} of the tests, accuracy of the others {:.3f}\n",
                       on[1].mean, on[1].sd, on[2].mean, on[3].mean);
            report["top4"] = on[1].mean;
            report["rejected"] = on[2].mean;
            report["accepted_accuracy"] = on[3].mean;
        }
    }
    report["cues"] = cues;
    std::vector<int> sizes;
    for (int n : {1, 2, 3, 5, 10, 15, 20})
        if (n <= per_object) sizes.push_back(n);
    fmt::print("\nlearning curve: combined, calibrated (the paper, 3 views: 0.60 at 1 sample, over 0.90 at 5)\n");
    std::string head = fmt::format("  {:<8}", "views");
    for (int n : sizes)
        head += fmt::format(" {:>7}", n);
    fmt::print("{}\n", head);
    std::vector<std::vector<Stat>> curves(3);
    nlohmann::json learning = nlohmann::json::array();
    for (int views = 1; views <= 3; ++views) {
        std::string line = fmt::format("  {:<8}", views);
        nlohmann::json row = {{"views", views}};
        for (int n : sizes) {
            const Stat s = protocol(n, Cue::Combined, 1, views)[0];
            curves[static_cast<size_t>(views - 1)].push_back(s);
            line += fmt::format(" {:>7.3f}", s.mean);
            row["accuracy"].push_back(s.mean);
        }
        row["samples"] = sizes;
        learning.push_back(row);
        fmt::print("{}\n", line);
    }
    report["learning"] = learning;
    plotLearning(sizes, curves, o.out + "/learning.png");
    plotCues(bars, o.out + "/accuracy.png");
    std::ofstream(o.out + "/report.json") << report.dump(2) << "\n";
    fmt::print("\n{}/report.json, {}/accuracy.png, {}/learning.png\n", o.out, o.out, o.out);
    return kOk;
}

} // namespace smx::eval
