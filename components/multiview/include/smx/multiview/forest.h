// The object classifier (Mustafa et al., section III-H): a random forest (OpenCV RTrees) of exactly 100
// trees, depth at most 10, no split below 5 samples, floor(log2 |f| + 1) variables tried a split (Gini);
// the prediction the class with most votes (eq. 9), its confidence the vote ratio. OpenCV draws each
// tree's bootstrap sample of the training set's size (the paper: half-size subsets, gamma = 0.5).
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace cv {
class FileStorage;
class FileNode;
} // namespace cv

namespace smx::multiview {

struct ObjectForestParams
{
    int trees = 100;          // section III-H: M = 100
    int max_depth = 10;       // "depth(n) > 10" ends a branch
    int min_sample_count = 5; // "|D_n| < 5" ends a branch
    int active_variables = 0; // 0: floor(log2 |f| + 1)
    unsigned seed = 1;        // OpenCV's RNG before training
};

struct Prediction
{
    int label = -1;        // the object with most votes (-1: none, untrained)
    float confidence = 0;  // its votes / trees
    std::vector<std::pair<int, float>> ranked; // every object with votes: (label, vote ratio), most first
};

class ObjectForest
{
  public:
    ObjectForest();
    ~ObjectForest();
    ObjectForest(ObjectForest&&) noexcept;
    ObjectForest& operator=(ObjectForest&&) noexcept;

    // Rows (one length) with their object labels (non-negative). Throws std::invalid_argument for empty
    // or ragged rows, a negative label or fewer than two objects.
    void train(const std::vector<std::vector<float>>& features, const std::vector<int>& labels,
               const ObjectForestParams& params = {});
    bool trained() const;
    int treeCount() const;
    int featureCount() const;
    // Throws std::invalid_argument for a row of the wrong length, std::logic_error untrained.
    Prediction predict(const std::vector<float>& features) const;
    // OpenCV's model file; load throws std::runtime_error "<path>: <what>".
    void save(const std::string& path) const;
    void load(const std::string& path);
    // The same inside another OpenCV file (a recognition model): write under the current node, read from one;
    // read throws std::runtime_error "<what>" for no forest.
    void write(cv::FileStorage& fs) const;
    void read(const cv::FileNode& node);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace smx::multiview
