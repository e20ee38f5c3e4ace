#include <smx/multiview/forest.h>

#include <smx/perception/random_forest.h>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace smx::multiview {

struct ObjectForest::Impl
{
    cv::Ptr<cv::ml::RTrees> forest;
    int features = 0;
};

ObjectForest::ObjectForest() : impl_(std::make_unique<Impl>()) {}
ObjectForest::~ObjectForest() = default;
ObjectForest::ObjectForest(ObjectForest&&) noexcept = default;
ObjectForest& ObjectForest::operator=(ObjectForest&&) noexcept = default;

void ObjectForest::train(const std::vector<std::vector<float>>& features, const std::vector<int>& labels,
                         const ObjectForestParams& p)
{
    perception::checkTrainingRows(features, labels, "object forest");
    const int dims = static_cast<int>(features[0].size());
    if (dims == 0) throw std::invalid_argument("object forest: rows of no features");
    const cv::Mat x = perception::rowMatrix(features, dims, "object forest");
    cv::Mat y(static_cast<int>(labels.size()), 1, CV_32S);
    std::set<int> objects;
    for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] < 0) throw std::invalid_argument("object forest: label " + std::to_string(labels[i]) + " is negative");
        y.at<int>(static_cast<int>(i)) = labels[i];
        objects.insert(labels[i]);
    }
    if (objects.size() < 2) throw std::invalid_argument("object forest: training needs two objects or more");
    // Section III-H: M = 100 trees; at each split "the first integer less than log2|f| + 1" features.
    const int active = p.active_variables > 0 ? p.active_variables
                                              : static_cast<int>(std::floor(std::log2(static_cast<double>(dims)) + 1));
    impl_->forest = perception::trainForest(
        x, y, {p.trees, p.max_depth, p.min_sample_count, std::min(active, dims), static_cast<uint64_t>(p.seed)});
    impl_->features = dims;
}

bool ObjectForest::trained() const
{
    return impl_->forest && impl_->forest->isTrained();
}

int ObjectForest::treeCount() const
{
    return trained() ? static_cast<int>(impl_->forest->getRoots().size()) : 0;
}

int ObjectForest::featureCount() const
{
    return impl_->features;
}

Prediction ObjectForest::predict(const std::vector<float>& features) const
{
    if (!trained()) throw std::logic_error("object forest: not trained");
    if (static_cast<int>(features.size()) != impl_->features)
        throw std::invalid_argument("object forest: a row of " + std::to_string(features.size()) + " features, trained on " +
                                    std::to_string(impl_->features));
    cv::Mat x(1, impl_->features, CV_32F);
    std::copy(features.begin(), features.end(), x.ptr<float>(0));
    cv::Mat votes;
    impl_->forest->getVotes(x, votes, 0); // row 0: the class labels; row 1: this sample's votes
    Prediction p;
    const float trees = static_cast<float>(treeCount());
    for (int c = 0; c < votes.cols; ++c) {
        const int n = votes.at<int>(1, c);
        if (n > 0) p.ranked.emplace_back(votes.at<int>(0, c), static_cast<float>(n) / trees);
    }
    std::stable_sort(p.ranked.begin(), p.ranked.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
    if (!p.ranked.empty()) {
        p.label = p.ranked.front().first; // eq. 9
        p.confidence = p.ranked.front().second;
    }
    return p;
}

void ObjectForest::save(const std::string& path) const
{
    if (!trained()) throw std::logic_error("object forest: not trained, nothing to save");
    impl_->forest->save(path);
}

void ObjectForest::load(const std::string& path)
{
    impl_->forest = perception::loadForest(path);
    impl_->features = impl_->forest->getVarCount();
}

void ObjectForest::write(cv::FileStorage& fs) const
{
    if (!trained()) throw std::logic_error("object forest: not trained, nothing to save");
    impl_->forest->write(fs);
}

void ObjectForest::read(const cv::FileNode& node)
{
    cv::Ptr<cv::ml::RTrees> f = cv::ml::RTrees::create();
    try {
        if (node.empty()) throw std::runtime_error("no forest");
        f->read(node);
    } catch (const cv::Exception& e) {
        throw std::runtime_error("not an OpenCV random forest (" + e.err + ")");
    }
    if (!f->isTrained() || f->getRoots().empty()) throw std::runtime_error("not an OpenCV random forest");
    impl_->forest = f;
    impl_->features = f->getVarCount();
}

} // namespace smx::multiview
