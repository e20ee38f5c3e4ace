#include <smx/perception/random_forest.h>

#include <algorithm>
#include <stdexcept>

namespace smx::perception {

void checkTrainingRows(const std::vector<std::vector<float>>& rows, const std::vector<int>& labels,
                       const std::string& who)
{
    if (rows.empty()) throw std::invalid_argument(who + ": no training rows");
    if (labels.size() != rows.size())
        throw std::invalid_argument(who + ": " + std::to_string(labels.size()) + " labels for " +
                                    std::to_string(rows.size()) + " rows");
}

cv::Mat rowMatrix(const std::vector<std::vector<float>>& rows, int expected, const std::string& who)
{
    cv::Mat m(static_cast<int>(rows.size()), expected, CV_32F);
    for (size_t i = 0; i < rows.size(); ++i) {
        if (static_cast<int>(rows[i].size()) != expected)
            throw std::invalid_argument(who + ": row " + std::to_string(i) + " has " + std::to_string(rows[i].size()) +
                                        " features, expected " + std::to_string(expected));
        std::copy(rows[i].begin(), rows[i].end(), m.ptr<float>(static_cast<int>(i)));
    }
    return m;
}

cv::Ptr<cv::ml::RTrees> trainForest(const cv::Mat& x, const cv::Mat& y, const ForestSettings& s)
{
    cv::theRNG().state = s.seed;
    auto f = cv::ml::RTrees::create();
    f->setMaxDepth(s.max_depth);
    f->setMinSampleCount(s.min_sample_count);
    f->setActiveVarCount(s.active_variables);
    f->setCalculateVarImportance(false);
    // Exactly `trees` trees: with an accuracy in the criteria OpenCV may stop growing early.
    f->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, s.trees, 0));
    f->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
    return f;
}

cv::Ptr<cv::ml::RTrees> loadForest(const std::string& path)
{
    cv::Ptr<cv::ml::RTrees> f;
    try {
        f = cv::ml::RTrees::load(path);
    } catch (const cv::Exception& e) {
        throw std::runtime_error(path + ": not an OpenCV random forest (" + e.msg + ")");
    }
    if (!f || !f->isTrained() || f->getRoots().empty())
        throw std::runtime_error(path + ": not an OpenCV random forest, or an empty one");
    return f;
}

} // namespace smx::perception
