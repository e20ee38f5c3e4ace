#include <smx/ecsad/edges.h>

#include <smx/perception/point_search.h>
#include <smx/perception/random_forest.h>

#include <Eigen/Eigenvalues>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::ecsad {

using perception::PointSearch;

namespace {

// The angle between two lines (directions without sign), 0..pi/2, as its cosine's magnitude.
float lineCos(const Eigen::Vector3f& a, const Eigen::Vector3f& b)
{
    const float n = a.norm() * b.norm();
    return n > 0 ? std::abs(a.dot(b)) / n : 1.0f;
}

// fn(i, neighbours) for every point i of `queries` with its k nearest points in `tree`, in parallel.
template <class Fn>
void forEachNearest(const PointSearch& tree, const pcl::PointCloud<pcl::PointXYZ>& queries, int k, Fn fn)
{
    const long n = static_cast<long>(queries.size());
#pragma omp parallel
    {
        std::vector<int> idx;
        std::vector<float> d2;
#pragma omp for schedule(static)
        for (long m = 0; m < n; ++m) {
            const size_t i = static_cast<size_t>(m);
            tree.nearest(queries[i].getVector3fMap(), k, idx, d2);
            fn(i, idx);
        }
    }
}

} // namespace

std::vector<float> smoothConfidences(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& confidence,
                                     int neighbours)
{
    if (confidence.size() != points.size())
        throw std::invalid_argument("edge smoothing: " + std::to_string(confidence.size()) + " confidences for " +
                                    std::to_string(points.size()) + " points");
    if (neighbours < 1) throw std::invalid_argument("edge smoothing over " + std::to_string(neighbours) + " points");
    std::vector<float> out(points.size(), 0.0f);
    if (points.empty()) return out;
    const int k = std::min<int>(neighbours, static_cast<int>(points.size()));
    // Section 4: "the ten closest points".
    forEachNearest(PointSearch(points), points, k, [&](size_t i, const std::vector<int>& idx) {
        double s = 0;
        for (int j : idx)
            s += confidence[static_cast<size_t>(j)];
        out[i] = idx.empty() ? confidence[i] : static_cast<float>(s / static_cast<double>(idx.size()));
    });
    return out;
}

std::vector<float> smoothConfidences(const EcsadCloud& cloud, const std::vector<float>& confidence, int neighbours)
{
    if (cloud.nearest_k < neighbours || neighbours < 1) return smoothConfidences(cloud.points, confidence, neighbours);
    if (confidence.size() != cloud.points.size())
        throw std::invalid_argument("edge smoothing: " + std::to_string(confidence.size()) + " confidences for " +
                                    std::to_string(cloud.points.size()) + " points");
    std::vector<float> out(confidence.size(), 0.0f);
    const size_t k = static_cast<size_t>(cloud.nearest_k);
    const long count = static_cast<long>(out.size());
#pragma omp parallel for schedule(static)
    for (long m = 0; m < count; ++m) {
        const size_t i = static_cast<size_t>(m);
        double s = 0;
        int n = 0;
        for (size_t j = 0; j < static_cast<size_t>(neighbours); ++j) { // section 4: "the ten closest points"
            const int q = cloud.nearest[i * k + j];
            if (q < 0) break;
            s += confidence[static_cast<size_t>(q)];
            ++n;
        }
        out[i] = n == 0 ? confidence[i] : static_cast<float>(s / n);
    }
    return out;
}

std::vector<bool> suppressNonMaxima(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& confidence,
                                    const std::vector<Eigen::Vector3f>& directions, const SuppressionParams& params)
{
    if (confidence.size() != points.size() || directions.size() != points.size())
        throw std::invalid_argument("edge suppression: " + std::to_string(confidence.size()) + " confidences and " +
                                    std::to_string(directions.size()) + " directions for " +
                                    std::to_string(points.size()) + " points");
    std::vector<bool> keep(points.size(), false);
    // The potential edges and their own tree: "the 20 closest edge points".
    pcl::PointCloud<pcl::PointXYZ> candidates;
    std::vector<size_t> original;
    for (size_t i = 0; i < points.size(); ++i)
        if (confidence[i] > params.min_confidence) {
            candidates.push_back(points[i]);
            original.push_back(i);
        }
    if (candidates.empty()) return keep;
    const PointSearch tree(candidates);
    const float cos_collinear = std::cos(params.collinearity_angle); // eq. 2: angle > 3/8 pi <=> |cos| < this
    const float cos_direction = std::cos(params.direction_angle);    // eq. 3: angle < pi/4 <=> |cos| > this
    // Whether N suppresses C: eq. 1-3 with N as the centre of the test.
    const auto suppresses = [&](size_t n, size_t c) {
        const Eigen::Vector3f d = points[c].getVector3fMap() - points[n].getVector3fMap();
        return confidence[n] > confidence[c] && lineCos(directions[n], d) < cos_collinear &&
               lineCos(directions[n], directions[c]) > cos_direction;
    };
    const int k = std::min<int>(params.neighbours + 1, static_cast<int>(candidates.size()));
    std::vector<char> kept(candidates.size(), 0);
    forEachNearest(tree, candidates, k, [&](size_t ci, const std::vector<int>& idx) {
        const size_t c = original[ci];
        bool suppressed = false;
        for (size_t t = 0; t < idx.size() && !suppressed; ++t) {
            const size_t n = original[static_cast<size_t>(idx[t])];
            if (n != c) suppressed = suppresses(n, c); // "if a neighbor point suppresses the center point"
        }
        kept[ci] = suppressed ? 0 : 1;
    });
    for (size_t ci = 0; ci < candidates.size(); ++ci)
        keep[original[ci]] = kept[ci] != 0;
    return keep;
}

namespace {

// The surface variation at each point for several radii from one neighbour search at the largest: the
// neighbours by distance, their moments (about the query point) summed scale by scale.
std::vector<std::vector<float>> variationAtRadii(const pcl::PointCloud<pcl::PointXYZ>& points, std::vector<float> radii)
{
    std::sort(radii.begin(), radii.end());
    std::vector<std::vector<float>> out(radii.size(), std::vector<float>(points.size(), 0.0f));
    if (points.empty() || radii.empty()) return out;
    const PointSearch tree(points);
    std::vector<int> idx;
    std::vector<float> d2;
    std::vector<size_t> order;
    for (size_t i = 0; i < points.size(); ++i) {
        tree.radius(points[i].getVector3fMap(), radii.back(), idx, d2);
        order.resize(idx.size());
        for (size_t k = 0; k < order.size(); ++k)
            order[k] = k;
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return d2[a] < d2[b]; });
        const Eigen::Vector3d q = points[i].getVector3fMap().cast<double>();
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
        size_t n = 0;
        for (size_t s = 0; s < radii.size(); ++s) {
            for (; n < order.size() && d2[order[n]] <= radii[s] * radii[s]; ++n) {
                const Eigen::Vector3d v = points[static_cast<size_t>(idx[order[n]])].getVector3fMap().cast<double>() - q;
                sum += v;
                second += v * v.transpose();
            }
            if (n < 3) continue;
            const Eigen::Vector3d mean = sum / static_cast<double>(n);
            const Eigen::Matrix3d c = second - static_cast<double>(n) * mean * mean.transpose(); // the scatter matrix
            const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c, Eigen::EigenvaluesOnly).eigenvalues();
            const double total = l.sum();
            // Section 6.1: lambda_0 / (lambda_0 + lambda_1 + lambda_2), lambda_0 the smallest.
            out[s][i] = total > 0 ? static_cast<float>(std::max(0.0, l(0)) / total) : 0.0f;
        }
    }
    return out;
}

} // namespace

std::vector<float> surfaceVariation(const pcl::PointCloud<pcl::PointXYZ>& points, float radius)
{
    return variationAtRadii(points, {radius})[0];
}

std::vector<float> multiScaleSurfaceVariation(const pcl::PointCloud<pcl::PointXYZ>& points, float radius)
{
    const std::vector<std::vector<float>> v = variationAtRadii(points, {radius, 1.5f * radius, 2.0f * radius, 2.5f * radius});
    std::vector<float> out(points.size(), 0.0f);
    for (const auto& scale : v)
        for (size_t i = 0; i < out.size(); ++i)
            out[i] += scale[i] / static_cast<float>(v.size());
    return out;
}

// ---------------------------------------------------------------------------------------------------------

struct EdgeForest::Impl
{
    cv::Ptr<cv::ml::RTrees> forest;
    int features = 0;
    // The trees flattened for voting (OpenCV's getVotes allocates per sample and tree: ten times slower):
    // 16 bytes a node; an inversed split has its children swapped; a leaf has var -1 and its vote in left.
    struct Node
    {
        int var = -1;
        float threshold = 0;
        int left = 0, right = 0;
    };
    std::vector<Node> nodes;
    std::vector<int> roots;

    void flatten()
    {
        nodes.clear();
        roots = forest->getRoots();
        // Which class index is "edge" (label 1): row 0 of getVotes lists the labels by class index.
        cv::Mat votes;
        forest->getVotes(cv::Mat::zeros(1, features, CV_32F), votes, 0);
        int edge_class = -1;
        for (int c = 0; c < votes.cols; ++c)
            if (votes.at<int>(0, c) == 1) edge_class = c;
        const auto& cv_nodes = forest->getNodes();
        const auto& cv_splits = forest->getSplits();
        for (const auto& n : cv_nodes) {
            Node f;
            if (n.split >= 0) {
                const auto& sp = cv_splits[static_cast<size_t>(n.split)];
                f.var = sp.varIdx;
                f.threshold = sp.c;
                // OpenCV: values <= c go left, the other way when the split is inversed.
                f.left = sp.inversed ? n.right : n.left;
                f.right = sp.inversed ? n.left : n.right;
            } else {
                f.left = n.classIdx == edge_class ? 1 : 0;
            }
            nodes.push_back(f);
        }
    }

    // Trees voting edge for rows [r0, r1) of x, tree by tree (a tree's nodes stay in cache).
    void edgeVotes(const cv::Mat& x, int r0, int r1, float* out) const
    {
        for (int r = r0; r < r1; ++r)
            out[r - r0] = 0;
        for (int root : roots)
            for (int r = r0; r < r1; ++r) {
                const float* v = x.ptr<float>(r);
                const Node* n = &nodes[static_cast<size_t>(root)];
                while (n->var >= 0)
                    n = &nodes[static_cast<size_t>(v[n->var] <= n->threshold ? n->left : n->right)];
                out[r - r0] += static_cast<float>(n->left);
            }
    }
};

EdgeForest::EdgeForest() : impl_(std::make_unique<Impl>()) {}
EdgeForest::~EdgeForest() = default;
EdgeForest::EdgeForest(EdgeForest&&) noexcept = default;
EdgeForest& EdgeForest::operator=(EdgeForest&&) noexcept = default;

namespace {

cv::Mat featureMatrix(const std::vector<std::vector<float>>& rows, int expected)
{
    return perception::rowMatrix(rows, expected, "edge forest");
}

} // namespace

void EdgeForest::train(const std::vector<std::vector<float>>& features, const std::vector<int>& labels,
                       const ForestParams& params)
{
    perception::checkTrainingRows(features, labels, "edge forest");
    cv::Mat y(static_cast<int>(labels.size()), 1, CV_32S);
    for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] != 0 && labels[i] != 1)
            throw std::invalid_argument("edge forest: label " + std::to_string(labels[i]) + " of row " +
                                        std::to_string(i) + " is neither 0 nor 1");
        y.at<int>(static_cast<int>(i)) = labels[i];
    }
    const int dims = static_cast<int>(features[0].size());
    const cv::Mat x = featureMatrix(features, dims);
    // Section 4: "an RF with 30 trees and a maximum tree depth of 15".
    impl_->forest = perception::trainForest(x, y,
                                            {params.trees, params.max_depth, params.min_sample_count,
                                             params.active_variables, static_cast<uint64_t>(params.seed)});
    impl_->features = dims;
    impl_->flatten();
}

bool EdgeForest::trained() const
{
    return impl_->forest && impl_->forest->isTrained();
}

int EdgeForest::featureCount() const
{
    return impl_->features;
}

int EdgeForest::treeCount() const
{
    return trained() ? static_cast<int>(impl_->forest->getRoots().size()) : 0;
}

std::vector<float> EdgeForest::edgeVotes(const std::vector<std::vector<float>>& features) const
{
    if (!trained()) throw std::invalid_argument("edge forest: not trained or loaded");
    std::vector<float> out(features.size(), 0.0f);
    if (features.empty()) return out;
    const cv::Mat x = featureMatrix(features, impl_->features);
    const int rows = x.rows, block = 1024, blocks = (rows + block - 1) / block;
#pragma omp parallel for schedule(dynamic, 1)
    for (int b = 0; b < blocks; ++b)
        impl_->edgeVotes(x, b * block, std::min(rows, (b + 1) * block), out.data() + static_cast<size_t>(b) * block);
    return out;
}

void EdgeForest::save(const std::string& path) const
{
    if (!trained()) throw std::runtime_error(path + ": no trained forest to save");
    impl_->forest->save(path);
}

void EdgeForest::load(const std::string& path)
{
    impl_->forest = perception::loadForest(path);
    impl_->features = impl_->forest->getVarCount();
    impl_->flatten();
}

std::vector<float> EdgeForest::openCvVotes(const std::vector<std::vector<float>>& features) const
{
    if (!trained()) throw std::invalid_argument("edge forest: not trained or loaded");
    std::vector<float> out(features.size(), 0.0f);
    if (features.empty()) return out;
    cv::Mat votes;
    impl_->forest->getVotes(featureMatrix(features, impl_->features), votes, 0);
    for (int c = 0; c < votes.cols; ++c)
        if (votes.at<int>(0, c) == 1)
            for (size_t i = 0; i < features.size(); ++i)
                out[i] = static_cast<float>(votes.at<int>(static_cast<int>(i) + 1, c));
    return out;
}

std::vector<float> forestConfidences(const EcsadCloud& cloud, const EdgeForest& forest)
{
    std::vector<std::vector<float>> rows;
    std::vector<size_t> which;
    for (size_t i = 0; i < cloud.descriptors.size(); ++i)
        if (cloud.descriptors[i].valid) {
            rows.push_back(cloud.descriptors[i].ecsad.values);
            which.push_back(i);
        }
    std::vector<float> conf(cloud.descriptors.size(), 0.0f);
    const std::vector<float> votes = forest.edgeVotes(rows); // section 4: the trees voting edge
    for (size_t k = 0; k < which.size(); ++k)
        conf[which[k]] = votes[k];
    return conf;
}

DetectedEdges detectEdges(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const DetectorParams& params,
                          const EdgeForest* forest)
{
    const auto t0 = std::chrono::steady_clock::now();
    if (forest && forest->featureCount() != static_cast<int>(descriptorSize(params.estimation.descriptor)))
        throw std::invalid_argument("edge forest expects " + std::to_string(forest->featureCount()) +
                                    " features, ECSAD gives " + std::to_string(descriptorSize(params.estimation.descriptor)));
    EstimationParams ep = params.estimation;
    ep.keep_nearest = std::max(ep.keep_nearest, params.smoothing_neighbours); // the smoothing without a second search
    EcsadEstimation est(ep);
    est.setInputCloud(cloud);
    EcsadCloud d;
    est.compute(d);
    DetectedEdges out;
    out.sampled = d.points.size();
    std::vector<float> conf(d.points.size(), 0.0f);
    if (forest) {
        conf = forestConfidences(d, *forest);
    } else {
        for (size_t i = 0; i < d.descriptors.size(); ++i)
            conf[i] = d.descriptors[i].valid ? d.descriptors[i].ecsad.curvature : 0.0f; // section 3's estimate
    }
    if (params.smoothing_neighbours > 1 && !d.points.empty()) conf = smoothConfidences(d, conf, params.smoothing_neighbours);
    out.min_confidence = params.min_confidence >= 0 ? params.min_confidence
                                                    : (forest ? 0.5f * static_cast<float>(forest->treeCount()) : 0.05f);
    std::vector<Eigen::Vector3f> dirs;
    for (const auto& e : d.descriptors)
        dirs.push_back(e.ecsad.frame.x);
    std::vector<bool> keep(conf.size());
    if (params.suppress) {
        SuppressionParams sp = params.suppression;
        sp.min_confidence = out.min_confidence;
        keep = suppressNonMaxima(d.points, conf, dirs, sp);
    } else {
        for (size_t i = 0; i < conf.size(); ++i)
            keep[i] = conf[i] > out.min_confidence;
    }
    for (size_t i = 0; i < conf.size(); ++i)
        if (keep[i]) {
            out.points.push_back(d.points[i]);
            out.directions.push_back(dirs[i]);
            out.confidences.push_back(conf[i]);
        }
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

} // namespace smx::ecsad
