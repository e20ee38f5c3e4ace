// Multi-view recognition benchmark (issue 8): the time to recognize one object from the work cell's three
// views -- per view the table's RANSAC plane, the Euclidean clusters, the colour calibration and the
// textlets, the merge, the signature (section III) and the forest's vote -- on samples of the simulated
// dataset, the forest trained on the other lightings' samples; then the pose from the nearest training
// instance (section V). Prints the median and maximum of the stages, the share recognized and posed;
// exit status 0 when the recognition's median is at most 100 ms and recognition plus pose at most 500 ms
// (the targets; the paper: "under 500 ms").
#include <smx/datasets/multiview.h>
#include <smx/multiview/forest.h>
#include <smx/multiview/instance_pose.h>
#include <smx/multiview/recognizer.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <vector>

using namespace smx::multiview;
using namespace smx::datasets;
using Clock = std::chrono::steady_clock;

namespace {

double ms(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"Multi-view object recognition: time a recognition (three views to an object id)"};
    int objects = 40, train = 4, test = 2;
    app.add_option("--objects", objects, "the catalogue's first this many")->check(CLI::Range(2, 40))->capture_default_str();
    app.add_option("--train", train, "training poses per object and lighting (standard and bright)")->check(CLI::Range(1, 20))->capture_default_str();
    app.add_option("--test", test, "test poses per object (dark light), each timed")->check(CLI::Range(1, 20))->capture_default_str();
    CLI11_PARSE(app, argc, argv);
    const Rig rig = makeRig();
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    std::vector<Instance> instances;
    for (int o = 0; o < objects; ++o)
        for (Lighting l : {Lighting::Standard, Lighting::Bright})
            for (int i = 0; i < train; ++i) {
                const Description d = describeObject(viewInputs(renderSample(catalogue()[static_cast<size_t>(o)], l, i, rig)));
                if (!d.ok) continue;
                x.push_back(d.signature.features(Cue::Combined));
                y.push_back(o);
                instances.push_back({o, d.textlets, d.signature});
            }
    ObjectForest forest;
    forest.train(x, y);
    std::vector<double> whole, views, signature, vote, pose, with_pose;
    std::vector<double> inliers;
    int right = 0, posed = 0;
    for (int o = 0; o < objects; ++o)
        for (int i = 0; i < test; ++i) {
            const std::vector<ViewInput> in = viewInputs(renderSample(catalogue()[static_cast<size_t>(o)], Lighting::Dark, i, rig));
            const auto t0 = Clock::now();
            std::vector<ViewTextlets> parts;
            for (size_t k = 0; k < in.size(); ++k)
                parts.push_back(describeView(in[k], k));
            const auto t1 = Clock::now();
            const Description d = mergeViews(parts);
            const auto t2 = Clock::now();
            const Prediction p = d.ok ? forest.predict(d.signature.features(Cue::Combined)) : Prediction{};
            const auto t3 = Clock::now();
            const InstancePose ip = p.label >= 0 ? estimateInstancePose(instances, p.label, d) : InstancePose{};
            const auto t4 = Clock::now();
            pose.push_back(ms(t3, t4));
            with_pose.push_back(ms(t0, t4));
            posed += ip.ok ? 1 : 0;
            if (ip.ok) inliers.push_back(ip.inlier_fraction);
            whole.push_back(ms(t0, t3));
            views.push_back(ms(t0, t1));
            signature.push_back(ms(t1, t2));
            vote.push_back(ms(t2, t3));
            right += p.label == o ? 1 : 0;
        }
    const size_t n = whole.size();
    fmt::print("{} objects, the forest from {} samples (standard and bright light), {} recognitions timed (dark light), one "
               "thread\n\n",
               objects, x.size(), n);
    fmt::print("  stage                                              median ms   max ms\n");
    fmt::print("  three views: table, clusters, calibration, textlets  {:>7.1f}  {:>7.1f}\n", median(views),
               *std::max_element(views.begin(), views.end()));
    fmt::print("  merge and signature (relations, histograms)          {:>7.1f}  {:>7.1f}\n", median(signature),
               *std::max_element(signature.begin(), signature.end()));
    fmt::print("  forest vote                                          {:>7.1f}  {:>7.1f}\n", median(vote),
               *std::max_element(vote.begin(), vote.end()));
    fmt::print("  recognition                                          {:>7.1f}  {:>7.1f}\n", median(whole),
               *std::max_element(whole.begin(), whole.end()));
    fmt::print("  pose: nearest instance, RANSAC, ICP                  {:>7.1f}  {:>7.1f}\n", median(pose),
               *std::max_element(pose.begin(), pose.end()));
    fmt::print("  recognition and pose                                 {:>7.1f}  {:>7.1f}\n", median(with_pose),
               *std::max_element(with_pose.begin(), with_pose.end()));
    fmt::print("\n  recognized {}/{} ({:.2f}); posed {}/{}, the instance's textlets fitting: median {:.2f}\n", right, n,
               double(right) / double(n), posed, n, median(inliers));
    const bool pass = median(whole) <= 100, pass_pose = median(with_pose) <= 500;
    fmt::print("\ntarget: a recognition in at most 100 ms (median): {:.1f} ms {}\n", median(whole), pass ? "PASS" : "FAIL");
    fmt::print("target: recognition and pose in at most 500 ms (median): {:.1f} ms {}\n", median(with_pose),
               pass_pose ? "PASS" : "FAIL");
    return pass && pass_pose ? 0 : 1;
}
