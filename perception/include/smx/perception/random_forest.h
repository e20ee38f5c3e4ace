// Random forests (Breiman 2001) on OpenCV's RTrees, as the ECSAD edge detector (Jorgensen, Buch, Kraft,
// section 4) and the multi-view object recognizer (Mustafa et al., section III-H) train and load them:
// rows of features, exactly the asked number of trees, seeded. Target smx_perception_forest.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace smx::perception {

struct ForestSettings
{
    int trees = 0;            // exactly this many (no accuracy criterion that stops growing early)
    int max_depth = 0;
    int min_sample_count = 0;
    int active_variables = 0; // features tried at each split (0: OpenCV's sqrt of the feature count)
    uint64_t seed = 1;        // OpenCV's forest draws from its global RNG, seeded with this
};

// Throws std::invalid_argument "<who>: no training rows" or "<who>: L labels for R rows".
void checkTrainingRows(const std::vector<std::vector<float>>& rows, const std::vector<int>& labels,
                       const std::string& who);

// The rows as a CV_32F matrix of `expected` columns; a row of another length throws std::invalid_argument
// "<who>: row i has n features, expected <expected>".
cv::Mat rowMatrix(const std::vector<std::vector<float>>& rows, int expected, const std::string& who);

// A classification forest on rows x (CV_32F) with labels y (one CV_32S column).
cv::Ptr<cv::ml::RTrees> trainForest(const cv::Mat& x, const cv::Mat& y, const ForestSettings& settings);

// A forest saved by OpenCV; throws std::runtime_error "<path>: not an OpenCV random forest ..." for anything
// else or an empty one.
cv::Ptr<cv::ml::RTrees> loadForest(const std::string& path);

} // namespace smx::perception
