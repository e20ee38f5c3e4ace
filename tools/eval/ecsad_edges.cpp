#include "ecsad_edges.h"

#include "common.h"

#include <smx/ecsad/ecsad_estimation.h>
#include <smx/ecsad/edges.h>
#include <smx/datasets/shapes.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pcl/features/fpfh.h>
#include <pcl/features/normal_3d.h>
#include <pcl/features/shot.h>
#include <pcl/filters/uniform_sampling.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/search/kdtree.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

namespace smx::eval {

namespace {

using namespace smx::ecsad;
using namespace smx::datasets;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
// One labeled cloud after down-sampling, with every feature the detectors need.
struct Prepared
{
    std::string source; // cad, stereo, kinect
    Cloud::Ptr points;
    std::vector<int> labels;
    std::vector<std::vector<float>> ecsad, fpfh, shot;
    std::vector<float> ecsad_curvature, curvature, multiscale;
    std::vector<bool> valid;
    // Milliseconds for the whole cloud.
    double t_ecsad = 0, t_normals = 0, t_fpfh = 0, t_shot = 0, t_curvature = 0, t_multiscale = 0;
};

Prepared prepare(const LabeledCloud& lc, const std::string& source, const Eigen::Vector3f& viewpoint, bool outward,
                 float resolution, bool baselines)
{
    Prepared p;
    p.source = source;
    auto input = pcl::make_shared<Cloud>(lc.points);
    p.points = pcl::make_shared<Cloud>();
    pcl::UniformSampling<pcl::PointXYZ> us; // section 3: "down-sampled to a uniform resolution"
    us.setInputCloud(input);
    us.setRadiusSearch(resolution);
    us.filter(*p.points);
    // The down-sampled points are input points: their labels by the nearest (the same) input point.
    pcl::KdTreeFLANN<pcl::PointXYZ> tree;
    tree.setInputCloud(input);
    std::vector<int> idx(1);
    std::vector<float> d2(1);
    for (const auto& q : p.points->points) {
        tree.nearestKSearch(q, 1, idx, d2);
        p.labels.push_back(lc.labels[static_cast<size_t>(idx[0])]);
    }
    const float radius = 5 * resolution;
    EstimationParams ep;
    ep.resolution = 0; // already down-sampled
    ep.support_radius = radius;
    ep.viewpoint = viewpoint;
    EcsadEstimation est(ep);
    est.setInputCloud(p.points);
    EcsadCloud out;
    auto t0 = Clock::now();
    est.compute(out);
    p.t_ecsad = msSince(t0);
    for (const auto& d : out.descriptors) {
        p.valid.push_back(d.valid);
        p.ecsad.push_back(d.valid ? d.ecsad.values : std::vector<float>(30, 3.14159265f));
        p.ecsad_curvature.push_back(d.valid ? d.ecsad.curvature : 0.0f);
    }
    t0 = Clock::now();
    p.curvature = surfaceVariation(*p.points, radius);
    p.t_curvature = msSince(t0);
    t0 = Clock::now();
    p.multiscale = multiScaleSurfaceVariation(*p.points, radius / 2);
    p.t_multiscale = msSince(t0);
    if (!baselines) return p;
    auto search = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
    pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(p.points);
    ne.setSearchMethod(search);
    ne.setRadiusSearch(radius);
    ne.setViewPoint(viewpoint.x(), viewpoint.y(), viewpoint.z());
    t0 = Clock::now();
    ne.compute(*normals);
    if (outward) { // a whole surface: normals away from the centroid (the paper: Hoppe et al. for models)
        Eigen::Vector4f c;
        pcl::compute3DCentroid(*p.points, c);
        for (size_t i = 0; i < normals->size(); ++i) {
            auto& n = (*normals)[i];
            if (n.getNormalVector3fMap().dot((*p.points)[i].getVector3fMap() - c.head<3>()) < 0)
                n.getNormalVector3fMap() *= -1;
        }
    }
    p.t_normals = msSince(t0);
    // FPFH and SHOT on the same points, normals and support; milliseconds.
    const auto describe = [&](auto& estimator, auto& out) {
        estimator.setInputCloud(p.points);
        estimator.setInputNormals(normals);
        estimator.setSearchMethod(search);
        estimator.setRadiusSearch(radius);
        const auto start = Clock::now();
        estimator.compute(out);
        return msSince(start);
    };
    pcl::FPFHEstimation<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
    pcl::PointCloud<pcl::FPFHSignature33> f;
    p.t_fpfh = describe(fpfh, f);
    pcl::SHOTEstimation<pcl::PointXYZ, pcl::Normal, pcl::SHOT352> shot;
    pcl::PointCloud<pcl::SHOT352> s;
    p.t_shot = describe(shot, s);
    const auto finiteRow = [](const float* v, int n) {
        std::vector<float> r(v, v + n);
        for (float& x : r)
            if (!std::isfinite(x)) x = 0;
        return r;
    };
    for (size_t i = 0; i < p.points->size(); ++i) {
        p.fpfh.push_back(finiteRow(f[i].histogram, 33));
        p.shot.push_back(finiteRow(s[i].descriptor, 352));
    }
    return p;
}

struct Method
{
    std::string name;
    cv::Scalar colour;
};

const std::vector<Method> kMethods = {
    {"ECSAD forest", {0, 0, 220}},       {"FPFH forest", {0, 150, 0}},         {"SHOT forest", {200, 120, 0}},
    {"ECSAD curvature", {160, 0, 160}},  {"curvature", {90, 90, 90}},          {"multi-scale curvature", {0, 160, 200}}};

struct Curve
{
    std::vector<double> one_minus_precision, recall;
    double average_precision = 0;
    size_t positives = 0, negatives = 0;
};

// (1 - precision) vs recall over all thresholds (Ignored points left out), and the average precision
// (the area under precision over recall, step-wise).
Curve prCurve(const std::vector<float>& conf, const std::vector<int>& labels)
{
    std::vector<size_t> order;
    Curve c;
    for (size_t i = 0; i < conf.size(); ++i)
        if (labels[i] != Ignored) {
            order.push_back(i);
            (labels[i] == Edge ? c.positives : c.negatives)++;
        }
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return conf[a] > conf[b]; });
    size_t tp = 0, fp = 0;
    double last_recall = 0;
    for (size_t k = 0; k < order.size(); ++k) {
        (labels[order[k]] == Edge ? tp : fp)++;
        if (k + 1 < order.size() && conf[order[k + 1]] == conf[order[k]]) continue; // one point per threshold
        const double precision = double(tp) / double(tp + fp), recall = c.positives ? double(tp) / c.positives : 0;
        c.average_precision += precision * (recall - last_recall);
        last_recall = recall;
        c.one_minus_precision.push_back(1 - precision);
        c.recall.push_back(recall);
    }
    return c;
}

double recallAt(const Curve& c, double one_minus_precision)
{
    double best = 0;
    for (size_t i = 0; i < c.recall.size(); ++i)
        if (c.one_minus_precision[i] <= one_minus_precision) best = std::max(best, c.recall[i]);
    return best;
}

void plotCurves(const std::map<std::string, Curve>& curves, const std::string& title, const std::string& file)
{
    const int w = 640, h = 480, left = 50, bottom = 40, top = 30, right = 20;
    cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    const auto at = [&](double x, double y) {
        return cv::Point(int(left + (w - left - right) * x), int(h - bottom - (h - bottom - top) * y));
    };
    for (int k = 0; k <= 10; k += 2) {
        const double v = k / 10.0;
        cv::line(img, at(v, 0), at(v, 1), cv::Scalar(230, 230, 230), 1);
        cv::line(img, at(0, v), at(1, v), cv::Scalar(230, 230, 230), 1);
        cv::putText(img, fmt::format("{:.1f}", v), at(v, 0) + cv::Point(-10, 16), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                    cv::Scalar(0, 0, 0));
        cv::putText(img, fmt::format("{:.1f}", v), at(0, v) + cv::Point(-32, 4), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                    cv::Scalar(0, 0, 0));
    }
    cv::rectangle(img, at(0, 1), at(1, 0), cv::Scalar(0, 0, 0), 1);
    cv::putText(img, "1 - precision", {w / 2 - 40, h - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    cv::putText(img, "recall", {4, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
    cv::putText(img, title, {left + 80, top - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    int row = 0;
    for (const Method& m : kMethods) {
        const auto it = curves.find(m.name);
        if (it == curves.end()) continue;
        const Curve& c = it->second;
        for (size_t i = 1; i < c.recall.size(); ++i)
            cv::line(img, at(c.one_minus_precision[i - 1], c.recall[i - 1]), at(c.one_minus_precision[i], c.recall[i]),
                     m.colour, 2);
        const cv::Point l = at(0.55, 0.42) + cv::Point(0, 18 * row++);
        cv::line(img, l, l + cv::Point(24, 0), m.colour, 3);
        cv::putText(img, fmt::format("{} (AP {:.2f})", m.name, c.average_precision), l + cv::Point(30, 4),
                    cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    cv::imwrite(file, img);
}

// Rows of Edge / NonEdge points (Ignored left out) of the training clouds.
void trainingRows(const std::vector<Prepared>& clouds, std::vector<std::vector<float>> Prepared::*feature,
                  std::vector<std::vector<float>>& x, std::vector<int>& y)
{
    for (const Prepared& p : clouds)
        for (size_t i = 0; i < p.labels.size(); ++i)
            if (p.labels[i] != Ignored && p.valid[i] && !(p.*feature).empty()) {
                x.push_back((p.*feature)[i]);
                y.push_back(p.labels[i] == Edge ? 1 : 0);
            }
}

} // namespace

int runEcsadEdges(const EcsadEdgesOptions& o)
{
    const bool tty = ::isatty(2) != 0;
    std::filesystem::create_directories(o.out);
    const float res = o.resolution;
    const ViewParams view;
    const Eigen::Vector3f above(0, 0, 10);
    // Training data (section 4: CAD models, stereo scenes, Kinect scenes): seed o.seed.
    std::mt19937 rng(o.seed);
    std::vector<Prepared> train;
    const auto kinds = allShapes();
    const int total_train = o.train_cad + 2 * o.train_views;
    for (int i = 0; i < o.train_cad; ++i) {
        progress(tty, train.size(), size_t(total_train), "training clouds");
        const Mesh m = makeShape(kinds[size_t(i) % kinds.size()], std::uniform_real_distribution<float>(0.06f, 0.14f)(rng), rng);
        train.push_back(prepare(sampleSurface(m, 0.0015f, rng), "cad", above, true, res, o.baselines));
    }
    for (int i = 0; i < o.train_views; ++i)
        for (const Sensor s : {Sensor::Stereo, Sensor::Kinect}) {
            progress(tty, train.size(), size_t(total_train), "training clouds");
            std::mt19937 scene_rng(o.seed * 7919u + unsigned(i));
            const Mesh scene = makeTableScene(scene_rng);
            train.push_back(prepare(viewOf(scene, s, rng, view), sensorName(s), view.camera, false, res, o.baselines));
        }
    // The forests: section 4's 30 trees of depth 15. Negatives at most 4 per positive (the paper's data
    // had 23: here that would grow the model file and training time without changing the ranking).
    struct Trained
    {
        std::string name;
        std::vector<std::vector<float>> Prepared::*feature;
        EdgeForest forest;
        double train_ms = 0;
        size_t positives = 0, negatives = 0;
    };
    std::vector<Trained> forests;
    forests.push_back({"ECSAD forest", &Prepared::ecsad, {}, 0, 0, 0});
    if (o.baselines) {
        forests.push_back({"FPFH forest", &Prepared::fpfh, {}, 0, 0, 0});
        forests.push_back({"SHOT forest", &Prepared::shot, {}, 0, 0, 0});
    }
    for (Trained& t : forests) {
        progress(tty, 0, 1, "training " + t.name);
        std::vector<std::vector<float>> x, xs;
        std::vector<int> y, ys;
        trainingRows(train, t.feature, x, y);
        std::mt19937 pick(o.seed + 17);
        const size_t pos = size_t(std::count(y.begin(), y.end(), 1));
        const double keep_neg = std::min(1.0, 4.0 * double(pos) / std::max<double>(1, double(y.size() - pos)));
        std::uniform_real_distribution<double> u(0, 1);
        for (size_t i = 0; i < y.size(); ++i)
            if (y[i] == 1 || u(pick) < keep_neg) {
                xs.push_back(std::move(x[i]));
                ys.push_back(y[i]);
            }
        t.positives = pos;
        t.negatives = ys.size() - pos;
        const auto t0 = Clock::now();
        t.forest.train(xs, ys);
        t.train_ms = msSince(t0);
    }
    if (!o.write_model.empty()) {
        forests[0].forest.save(o.write_model);
        std::cout << "ECSAD forest written to " << o.write_model << "\n";
    }
    // Test data: seed o.seed + 1000, per source.
    std::mt19937 trng(o.seed + 1000);
    std::map<std::string, std::vector<Prepared>> test;
    const std::vector<std::string> sources = {"cad", "stereo", "kinect"};
    for (int i = 0; i < o.test_clouds; ++i) {
        progress(tty, size_t(i), size_t(o.test_clouds), "test clouds");
        const Mesh m = makeShape(kinds[size_t(i) % kinds.size()], std::uniform_real_distribution<float>(0.06f, 0.14f)(trng), trng);
        test["cad"].push_back(prepare(sampleSurface(m, 0.0015f, trng), "cad", above, true, res, o.baselines));
        std::mt19937 scene_rng(o.seed * 7919u + 100000u + unsigned(i));
        const Mesh scene = makeTableScene(scene_rng);
        for (const Sensor s : {Sensor::Stereo, Sensor::Kinect})
            test[sensorName(s)].push_back(prepare(viewOf(scene, s, trng, view), sensorName(s), view.camera, false, res, o.baselines));
    }
    // Confidences per method and source, and the time of classification.
    nlohmann::json report;
    report["seed"] = o.seed;
    report["resolution_m"] = res;
    std::map<std::string, double> classify_ms;
    size_t test_points = 0;
    std::cout << fmt::format("ECSAD edges (seed {}): training {} clouds ({} CAD-like shapes, {} stereo-like and {} "
                             "Kinect-like views of table tops), testing {} per source; {:.0f} mm resolution, {:.0f} mm "
                             "support\n",
                             o.seed, train.size(), o.train_cad, o.train_views, o.train_views, o.test_clouds,
                             res * 1000, 5 * res * 1000);
    for (const Trained& t : forests)
        std::cout << fmt::format("  {}: {} edge and {} non-edge training points, {} trees, trained in {:.1f} s\n", t.name,
                                 t.positives, t.negatives, t.forest.treeCount(), t.train_ms / 1000);
    std::cout << "\n  (1 - precision) vs recall: average precision, and recall at 1 - precision = 0.1 / 0.2\n";
    std::cout << fmt::format("  {:<24}", "");
    for (const auto& s : sources)
        std::cout << fmt::format(" {:>22}", s + "-like");
    std::cout << "\n";
    std::map<std::string, std::map<std::string, Curve>> curves;
    for (const auto& source : sources) {
        std::vector<int> labels;
        std::map<std::string, std::vector<float>> conf;
        for (const Prepared& p : test[source]) {
            labels.insert(labels.end(), p.labels.begin(), p.labels.end());
            test_points += p.labels.size();
            for (const Trained& t : forests) {
                const auto t0 = Clock::now();
                const std::vector<float> v = t.forest.edgeVotes(p.*(t.feature));
                classify_ms[t.name] += msSince(t0);
                auto& c = conf[t.name];
                c.insert(c.end(), v.begin(), v.end());
            }
            auto& ec = conf["ECSAD curvature"];
            ec.insert(ec.end(), p.ecsad_curvature.begin(), p.ecsad_curvature.end());
            auto& cu = conf["curvature"];
            cu.insert(cu.end(), p.curvature.begin(), p.curvature.end());
            auto& ms = conf["multi-scale curvature"];
            ms.insert(ms.end(), p.multiscale.begin(), p.multiscale.end());
        }
        for (const auto& [name, c] : conf)
            curves[source][name] = prCurve(c, labels);
        plotCurves(curves[source], source + "-like test clouds", o.out + "/pr_" + source + ".png");
    }
    for (const Method& m : kMethods) {
        if (!curves["cad"].count(m.name)) continue;
        std::cout << fmt::format("  {:<24}", m.name);
        for (const auto& source : sources) {
            const Curve& c = curves[source][m.name];
            std::cout << fmt::format(" {:>8.3f} ({:.2f} / {:.2f})", c.average_precision, recallAt(c, 0.1), recallAt(c, 0.2));
            report["sources"][source][m.name] = {{"average_precision", c.average_precision},
                                                 {"recall_at_0.1", recallAt(c, 0.1)},
                                                 {"recall_at_0.2", recallAt(c, 0.2)},
                                                 {"positives", c.positives},
                                                 {"negatives", c.negatives},
                                                 {"one_minus_precision", c.one_minus_precision},
                                                 {"recall", c.recall}};
        }
        std::cout << "\n";
    }
    // Timing (section 6.1's table): descriptor plus classification per point, over the test clouds.
    double t_ecsad = 0, t_normals = 0, t_fpfh = 0, t_shot = 0, t_curv = 0, t_ms = 0;
    for (const auto& [source, clouds] : test)
        for (const Prepared& p : clouds) {
            t_ecsad += p.t_ecsad;
            t_normals += p.t_normals;
            t_fpfh += p.t_fpfh;
            t_shot += p.t_shot;
            t_curv += p.t_curvature;
            t_ms += p.t_multiscale;
        }
    const double n = std::max<double>(1, double(test_points));
    std::cout << fmt::format("\n  timing over {} test points (us a point): descriptor + classification = total\n", test_points);
    const auto timing = [&](const std::string& name, double desc, double cls) {
        std::cout << fmt::format("  {:<24} {:>8.1f} + {:>6.1f} = {:>8.1f}\n", name, 1000 * desc / n, 1000 * cls / n,
                                 1000 * (desc + cls) / n);
        report["timing_us_per_point"][name] = {{"descriptor", 1000 * desc / n}, {"classification", 1000 * cls / n}};
    };
    timing("ECSAD forest", t_ecsad, classify_ms["ECSAD forest"]);
    if (o.baselines) {
        timing("FPFH forest (+ normals)", t_fpfh + t_normals, classify_ms["FPFH forest"]);
        timing("SHOT forest (+ normals)", t_shot + t_normals, classify_ms["SHOT forest"]);
    }
    timing("ECSAD curvature", t_ecsad, 0);
    timing("curvature", t_curv, 0);
    timing("multi-scale curvature", t_ms, 0);
    std::ofstream(o.out + "/report.json") << report.dump(1) << "\n";
    std::cout << "report: " << o.out << "/report.json, pr_cad.png, pr_stereo.png, pr_kinect.png\n";
    return 0;
}

} // namespace smx::eval
