// smx eval sec-learning (see sec_learning.h): the experiments of section 4 on generated recordings.
#include "sec_learning.h"

#include "common.h"
#include "push_verification.h" // exit statuses

#include <smx/sec/classifier.h>
#include <smx/datasets/demonstrations.h>
#include <smx/sec/decompose.h>
#include <smx/sec/denoise.h>
#include <smx/sec/extract.h>
#include <smx/sec/learner.h>
#include <smx/sec/similarity.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>
#include <set>
#include <thread>

namespace smx::eval {
namespace {

using datasets::Manipulation;

// Section 4: cutting and chopping have the same SEC; they are one class.
std::string className(Manipulation m)
{
    return m == Manipulation::Cutting || m == Manipulation::Chopping ? "cutting/chopping" : datasets::manipulationName(m);
}

struct Sample
{
    Manipulation kind;
    sec::Sec chain;
};

// Section 3.3 and appendix A: the de-noised event chain of a recording.
sec::Sec chainOf(const std::vector<sec::SceneGraph>& frames)
{
    const sec::KeyFrameSegments segments = sec::keyFrameSegments(frames);
    return sec::denoise(sec::extractSec(frames), &segments).sec;
}

const sec::SimilarityFunction kSimilarity = [](const sec::Sec& a, const sec::Sec& b) { return sec::similarity(a, b); };

struct Model
{
    uint64_t label = 0;
    std::map<std::string, int> members; // class -> samples
    int size = 0;
    std::string majority;
    int falsePositives = 0; // members not of the majority class
};

struct OrderResult
{
    std::vector<double> tau; // after each sample
    std::vector<Model> models;
    std::vector<sec::SecModel> learned;
    bool sevenClean = false; // the models with > 10 samples are exactly the 7 classes, each pure
};

OrderResult learnInOrder(const std::vector<Sample>& samples, const std::vector<size_t>& order)
{
    OrderResult r;
    sec::SecLearner learner(kSimilarity);
    std::vector<size_t> idOf; // sample id (learner) -> index in samples
    for (size_t i : order) {
        const sec::SampleReport rep = learner.learn(samples[i].chain);
        if (idOf.size() <= rep.sample) idOf.resize(rep.sample + 1);
        idOf[rep.sample] = i;
        r.tau.push_back(learner.tau());
    }
    r.learned = learner.models();
    std::set<std::string> bigClasses;
    bool pure = true;
    int big = 0;
    for (const sec::SecModel& m : learner.models()) {
        Model s;
        s.label = m.label();
        for (uint64_t id : m.samples())
            ++s.members[className(samples[idOf.at(id)].kind)], ++s.size;
        int most = 0;
        for (const auto& [c, n] : s.members)
            if (n > most) most = n, s.majority = c;
        s.falsePositives = s.size - most;
        if (s.size > 10) {
            ++big;
            bigClasses.insert(s.majority);
            pure = pure && s.falsePositives == 0;
        }
        r.models.push_back(s);
    }
    std::sort(r.models.begin(), r.models.end(), [](const Model& a, const Model& b) { return a.size > b.size; });
    r.sevenClean = pure && big == 7 && bigClasses.size() == 7;
    return r;
}

struct Scores
{
    int correct = 0, wrong = 0, unknown = 0;
    std::map<std::string, std::map<std::string, int>> confusion; // truth -> predicted (or "unknown")
    double precision() const { return correct + wrong ? double(correct) / (correct + wrong) : 0; }
    double recall() const
    {
        const int n = correct + wrong + unknown;
        return n ? double(correct) / n : 0;
    }
};

// The classes: the models with more than 10 samples, named by their majority class (section 4.3).
struct Classes
{
    std::vector<std::string> names; // per class of the classifier
    std::optional<sec::SecClassifier> classifier;
};

Classes classesOf(const OrderResult& r, double threshold)
{
    Classes c;
    std::vector<sec::SecClass> classes;
    for (const sec::SecModel& m : r.learned) {
        const auto it = std::find_if(r.models.begin(), r.models.end(), [&](const Model& s) { return s.label == m.label(); });
        if (it == r.models.end() || it->size <= 10) continue;
        classes.push_back({m.label(), m.sec()});
        c.names.push_back(it->majority);
    }
    sec::ClassifierParams p;
    p.static_threshold = threshold;
    c.classifier.emplace(classes, kSimilarity, p);
    return c;
}

std::string predict(const Classes& c, const sec::Sec& chain)
{
    const sec::Classification k = c.classifier->classify(chain);
    if (k.unknown) return "unknown";
    for (size_t i = 0; i < c.classifier->classes().size(); ++i)
        if (c.classifier->classes()[i].label == k.label) return c.names[i];
    return "unknown";
}

void score(Scores& s, const std::string& truth, const std::string& predicted)
{
    ++s.confusion[truth][predicted];
    if (predicted == "unknown")
        ++s.unknown;
    else if (predicted == truth)
        ++s.correct;
    else
        ++s.wrong;
}

// tau over the samples of one pass as a line plot.
void plotTau(const std::vector<double>& tau, const std::string& file)
{
    const int w = 640, h = 360, m = 40;
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::rectangle(img, {m, m / 2}, {w - m / 2, h - m}, cv::Scalar(0, 0, 0), 1);
    auto at = [&](size_t i, double t) {
        const double x = m + (w - 1.5 * m) * double(i) / std::max<size_t>(1, tau.size() - 1);
        const double y = (h - m) - (h - 1.5 * m) * t / 100.0;
        return cv::Point(int(x), int(y));
    };
    for (int t = 0; t <= 100; t += 20) {
        cv::line(img, at(0, t), {w - m / 2, at(0, t).y}, cv::Scalar(220, 220, 220), 1);
        cv::putText(img, std::to_string(t), {4, at(0, t).y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    for (size_t i = 1; i < tau.size(); ++i)
        cv::line(img, at(i - 1, tau[i - 1]), at(i, tau[i]), cv::Scalar(200, 80, 0), 2);
    cv::putText(img, "tau over samples (one pass)", {m + 10, m}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    cv::imwrite(file, img);
}

void plotConfusion(const Scores& s, const std::vector<std::string>& rows, const std::string& title,
                   const std::string& file)
{
    std::vector<std::string> cols = rows;
    cols.push_back("unknown");
    const int cell = 44, left = 130, top = 60;
    cv::Mat img(top + cell * int(rows.size()) + 10, left + cell * int(cols.size()) + 10, CV_8UC3,
                cv::Scalar(255, 255, 255));
    cv::putText(img, title, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    for (size_t i = 0; i < rows.size(); ++i) {
        cv::putText(img, rows[i], {4, top + cell * int(i) + cell / 2 + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35,
                    cv::Scalar(0, 0, 0));
        const auto row = s.confusion.find(rows[i]);
        int total = 0;
        if (row != s.confusion.end())
            for (const auto& [k, n] : row->second)
                total += n;
        for (size_t j = 0; j < cols.size(); ++j) {
            const int n = row == s.confusion.end() || !row->second.count(cols[j]) ? 0 : row->second.at(cols[j]);
            const double f = total ? double(n) / total : 0;
            const cv::Rect r(left + cell * int(j), top + cell * int(i), cell - 2, cell - 2);
            cv::rectangle(img, r, cv::Scalar(255 - 200 * f, 255 - 120 * f, 255 - 40 * f), cv::FILLED);
            if (n) cv::putText(img, std::to_string(n), {r.x + 8, r.y + 27}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
        }
    }
    for (size_t j = 0; j < cols.size(); ++j)
        cv::putText(img, cols[j].substr(0, 6), {left + cell * int(j) + 2, top - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.33,
                    cv::Scalar(0, 0, 0));
    cv::imwrite(file, img);
}

nlohmann::json toJson(const Scores& s)
{
    return {{"precision", s.precision()},
            {"recall", s.recall()},
            {"correct", s.correct},
            {"wrong", s.wrong},
            {"unknown", s.unknown},
            {"confusion", s.confusion}};
}

} // namespace

struct Part
{
    std::string truth;
    sec::Sec chain;
};

// Everything one run at one noise level measures.
struct Experiment
{
    double noise = 1;
    std::vector<Sample> training, pouring;
    std::vector<Part> chainedParts;
    size_t sequences = 0;
    int parts = 0;
    OrderResult first;
    double passMs = 0;
    std::vector<OrderResult> results;
    double ordersS = 0;
    Classes classes;
    Scores validation, testing, novel, novelInChains;
};

struct OrdersSummary
{
    int clean = 0;
    double tauMean = 0, tauWorst = 0;
    std::map<size_t, int> modelCounts; // models with > 10 samples -> orders
};

OrdersSummary summarize(const std::vector<OrderResult>& results)
{
    OrdersSummary s;
    for (const OrderResult& r : results) {
        s.clean += r.sevenClean;
        s.tauMean += r.tau.empty() ? 0 : r.tau.back();
        int big = 0;
        for (const Model& m : r.models)
            big += m.size > 10;
        ++s.modelCounts[size_t(big)];
    }
    s.tauMean /= double(std::max<size_t>(1, results.size()));
    for (const OrderResult& r : results)
        s.tauWorst = std::max(s.tauWorst, std::abs((r.tau.empty() ? 0 : r.tau.back()) - s.tauMean));
    return s;
}

// Section 4 at one noise level; `stage` names it in the progress line.
Experiment runExperiment(const SecLearningOptions& o, double noise, const std::string& stage)
{
    Experiment x;
    x.noise = noise;
    const bool tty = ::isatty(2) != 0;
    const auto step = [&](int k, const std::string& what) { progress(tty, k, 4, stage + what); };
    datasets::GeneratorParams gp;
    gp.seed = o.seed;
    gp.noise_level = noise;
    gp.chain_hand_leaves_probability = o.chain_hand_leaves;
    // The recordings and their de-noised chains (section 3.3, appendix A).
    step(0, "generating recordings");
    std::vector<Sample>& training = x.training;
    std::vector<Sample>& pouring = x.pouring;
    for (const datasets::Demonstration& d : datasets::trainingSet(o.seed, gp))
        training.push_back({d.kind, chainOf(d.frames)});
    for (const datasets::Demonstration& d : datasets::pouringSet(o.seed, gp))
        pouring.push_back({d.kind, chainOf(d.frames)});
    std::vector<Part>& chainedParts = x.chainedParts;
    const std::vector<datasets::ChainedSequence> sequences = datasets::chainedSet(o.seed, gp);
    x.sequences = sequences.size();
    for (const datasets::ChainedSequence& c : sequences) {
        x.parts += int(c.parts.size());
        // The chain split by its main manipulator; each piece named by the part it overlaps most.
        for (const auto& range : sec::decomposeByManipulator(c.frames, c.manipulator)) {
            std::string truth = "?";
            uint64_t best = 0;
            for (const auto& [kind, r] : c.parts) {
                const uint64_t lo = std::max(r.first, range.first), hi = std::min(r.second, range.second);
                if (hi > lo && hi - lo > best) best = hi - lo, truth = className(kind);
            }
            chainedParts.push_back({truth, chainOf(sec::framedPart(c.frames, range, c.manipulator))});
        }
    }

    if (o.chains && noise == o.noise) {
        for (size_t i = 0; i < training.size(); ++i)
            std::cout << fmt::format("sample {} ({}):\n{}", i, datasets::manipulationName(training[i].kind),
                                     training[i].chain.str());
        std::cout << "\n";
    }
    // One pass in random order (section 4.1).
    step(1, "one pass");
    std::mt19937 rng(o.seed);
    std::vector<size_t> order(training.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    const auto t0 = std::chrono::steady_clock::now();
    x.first = learnInOrder(training, order);
    x.passMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

    // 100 independent orders, on both cores (section 4.2).
    std::vector<std::vector<size_t>> orders;
    for (int k = 0; k < o.orders; ++k) {
        std::shuffle(order.begin(), order.end(), rng);
        orders.push_back(order);
    }
    std::vector<OrderResult>& results = x.results;
    results.resize(orders.size());
    std::atomic<size_t> next{0}, done{0};
    std::mutex printing;
    const auto t1 = std::chrono::steady_clock::now();
    auto worker = [&] {
        for (size_t k = next++; k < orders.size(); k = next++) {
            results[k] = learnInOrder(training, orders[k]);
            std::lock_guard<std::mutex> lock(printing);
            step(2, fmt::format("orders {}/{}", ++done, orders.size()));
        }
    };
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < std::max(1u, o.threads); ++w)
        pool.emplace_back(worker);
    for (std::thread& t : pool)
        t.join();
    x.ordersS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();

    // Validation and testing with the first pass's models as classes (section 4.3).
    step(3, "classifying");
    x.classes = classesOf(x.first, o.threshold);
    for (const Sample& s : training)
        score(x.validation, className(s.kind), predict(x.classes, s.chain));
    for (const Sample& s : pouring)
        score(x.novel, "pouring", predict(x.classes, s.chain));
    for (const Part& p : chainedParts)
        score(p.truth == "pouring" ? x.novelInChains : x.testing, p.truth, predict(x.classes, p.chain));
    step(4, "done");
    return x;
}



int runSecLearning(const SecLearningOptions& o)
{
    std::error_code ec;
    std::filesystem::create_directories(o.out, ec);
    if (ec) {
        std::cerr << "smx eval: error: cannot create " << o.out << ": " << ec.message() << "\n";
        return kFailure;
    }
    const Experiment x = runExperiment(o, o.noise, "");
    // Noise robustness (issue 6): the same experiment with the generator's noise doubled.
    std::optional<Experiment> doubled;
    if (o.compare_doubled_noise && o.noise > 0) doubled = runExperiment(o, 2 * o.noise, "doubled noise: ");
    const std::vector<Sample>& training = x.training;
    const std::vector<Sample>& pouring = x.pouring;
    const OrderResult& first = x.first;
    const std::vector<OrderResult>& results = x.results;
    const Classes& classes = x.classes;
    const Scores &validation = x.validation, &testing = x.testing, &novel = x.novel, &novelInChains = x.novelInChains;
    const double passMs = x.passMs, ordersS = x.ordersS;

    // --- Report --------------------------------------------------------------------------------------
    std::cout << fmt::format("SEC learning (seed {}, noise level {}): {} training samples, {} pourings, {} chained "
                             "sequences with {} parts ({} pieces after decomposition)\n\n",
                             o.seed, o.noise, training.size(), pouring.size(), x.sequences, x.parts,
                             x.chainedParts.size());
    std::cout << fmt::format("One pass in random order ({:.1f} ms): {} models, tau at the end {:.1f}\n", passMs,
                             first.models.size(), first.tau.empty() ? 0.0 : first.tau.back());
    std::cout << "  model  samples  majority            false positives  members\n";
    for (const Model& m : first.models) {
        std::string members;
        for (const auto& [c, n] : m.members)
            members += fmt::format("{}{} {}", members.empty() ? "" : ", ", n, c);
        std::cout << fmt::format("  {:5}  {:7}  {:<18}  {:15}  {}\n", m.label, m.size, m.majority, m.falsePositives,
                                 members);
    }
    const OrdersSummary sum = summarize(results);
    const int clean = sum.clean;
    const double tauMean = sum.tauMean, tauWorst = sum.tauWorst;
    const std::map<size_t, int>& modelCounts = sum.modelCounts;
    std::cout << fmt::format("\n{} independent orders ({:.2f} s on {} threads):\n", results.size(), ordersS, o.threads);
    std::cout << fmt::format("  orders whose models with > 10 samples are exactly the 7 classes, each pure: {} of {} "
                             "(target: all)\n",
                             clean, results.size());
    std::string counts;
    for (const auto& [n, k] : modelCounts)
        counts += fmt::format("{}{} models: {}", counts.empty() ? "" : ", ", n, k);
    std::cout << "  models with > 10 samples per order: " << counts << "\n";
    std::cout << fmt::format("  final tau: mean {:.1f}, farthest from it {:.1f} (target within 10; the paper: always "
                             "72)\n",
                             tauMean, tauWorst);
    std::cout << fmt::format("\nClassification with the first pass's {} models of > 10 samples, static threshold {}:\n",
                             classes.names.size(), o.threshold);
    std::cout << fmt::format("  validation (training set): precision {:.3f}, recall {:.3f} (target 0.99 / 0.85; "
                             "paper 1.00 / 0.87)\n",
                             validation.precision(), validation.recall());
    std::cout << fmt::format("  testing (chained pieces):  precision {:.3f}, recall {:.3f} (target 0.95 / 0.85; "
                             "paper 0.99 / 0.92)\n",
                             testing.precision(), testing.recall());
    std::cout << fmt::format("  pouring (novel): {} of {} unknown; in the chains {} of {} unknown (target: all)\n",
                             novel.unknown, pouring.size(), novelInChains.unknown,
                             novelInChains.correct + novelInChains.wrong + novelInChains.unknown);

    if (doubled) {
        const OrdersSummary d = summarize(doubled->results);
        const auto row = [](const std::string& what, const std::string& a, const std::string& b) {
            std::cout << fmt::format("  {:<52} {:>14} {:>14}\n", what, a, b);
        };
        std::cout << fmt::format("\nNoise doubled (level {} against {}; the same seed, the same orders):\n", 2 * o.noise,
                                 o.noise);
        row("", fmt::format("level {}", o.noise), fmt::format("level {}", 2 * o.noise));
        row("one pass: models", std::to_string(first.models.size()), std::to_string(doubled->first.models.size()));
        row("one pass: tau at the end", fmt::format("{:.1f}", first.tau.empty() ? 0.0 : first.tau.back()),
            fmt::format("{:.1f}", doubled->first.tau.empty() ? 0.0 : doubled->first.tau.back()));
        row("orders with exactly the 7 classes, each pure", fmt::format("{} of {}", clean, results.size()),
            fmt::format("{} of {}", d.clean, doubled->results.size()));
        row("final tau: mean / farthest from it", fmt::format("{:.1f} / {:.1f}", tauMean, tauWorst),
            fmt::format("{:.1f} / {:.1f}", d.tauMean, d.tauWorst));
        row("validation: precision / recall",
            fmt::format("{:.3f} / {:.3f}", validation.precision(), validation.recall()),
            fmt::format("{:.3f} / {:.3f}", doubled->validation.precision(), doubled->validation.recall()));
        row("testing (chained pieces): precision / recall",
            fmt::format("{:.3f} / {:.3f}", testing.precision(), testing.recall()),
            fmt::format("{:.3f} / {:.3f}", doubled->testing.precision(), doubled->testing.recall()));
        row("pouring unknown (single / in chains)",
            fmt::format("{}/{}, {}/{}", novel.unknown, pouring.size(), novelInChains.unknown,
                        novelInChains.correct + novelInChains.wrong + novelInChains.unknown),
            fmt::format("{}/{}, {}/{}", doubled->novel.unknown, doubled->pouring.size(), doubled->novelInChains.unknown,
                        doubled->novelInChains.correct + doubled->novelInChains.wrong +
                            doubled->novelInChains.unknown));
    }

    nlohmann::json report;
    report["seed"] = o.seed;
    report["noise_level"] = o.noise;
    report["one_pass"]["ms"] = passMs;
    report["one_pass"]["tau"] = first.tau;
    for (const Model& m : first.models)
        report["one_pass"]["models"].push_back(
            {{"label", m.label}, {"samples", m.size}, {"majority", m.majority}, {"false_positives", m.falsePositives},
             {"members", m.members}});
    report["orders"] = {{"count", results.size()},
                        {"seconds", ordersS},
                        {"seven_clean", clean},
                        {"tau_mean", tauMean},
                        {"tau_farthest", tauWorst}};
    for (const OrderResult& r : results) {
        nlohmann::json j{{"tau", r.tau.empty() ? 0 : r.tau.back()}, {"seven_clean", r.sevenClean}};
        for (const Model& m : r.models)
            if (m.size > 10) j["models"].push_back({{"samples", m.size}, {"majority", m.majority}, {"false_positives", m.falsePositives}});
        report["orders"]["runs"].push_back(j);
    }
    report["validation"] = toJson(validation);
    report["testing"] = toJson(testing);
    report["pouring"] = toJson(novel);
    report["pouring_in_chains"] = toJson(novelInChains);
    if (doubled) {
        const OrdersSummary d = summarize(doubled->results);
        report["noise_doubled"] = {{"noise_level", doubled->noise},
                                   {"one_pass_models", doubled->first.models.size()},
                                   {"one_pass_tau", doubled->first.tau.empty() ? 0.0 : doubled->first.tau.back()},
                                   {"orders_seven_clean", d.clean},
                                   {"tau_mean", d.tauMean},
                                   {"tau_farthest", d.tauWorst},
                                   {"validation", toJson(doubled->validation)},
                                   {"testing", toJson(doubled->testing)},
                                   {"pouring", toJson(doubled->novel)},
                                   {"pouring_in_chains", toJson(doubled->novelInChains)}};
    }
    std::ofstream(o.out + "/report.json") << report.dump(2) << "\n";
    std::vector<std::string> names;
    for (Manipulation m : datasets::trainingManipulations())
        if (std::find(names.begin(), names.end(), className(m)) == names.end()) names.push_back(className(m));
    plotTau(first.tau, o.out + "/tau.png");
    plotConfusion(validation, names, "validation (training set)", o.out + "/confusion_validation.png");
    names.push_back("pouring");
    Scores chained = testing;
    for (const auto& [t, row] : novelInChains.confusion)
        for (const auto& [p, n] : row)
            chained.confusion[t][p] += n;
    plotConfusion(chained, names, "testing (chained pieces)", o.out + "/confusion_testing.png");
    std::cout << "report: " << o.out << "/report.json, tau.png, confusion_validation.png, confusion_testing.png\n";
    return kOk;
}

} // namespace smx::eval
