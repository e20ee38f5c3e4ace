// Edge confidences and edge thinning (sections 4-5 of Jørgensen, Buch, Kraft): the confidence from the
// ECSAD curvature or from a random forest over descriptors (the number of trees voting edge), the
// baselines of section 6.1 (curvature and multi-scale curvature), smoothing over the ten closest points
// and non-maximum suppression over the twenty closest edge points with eq. 1-3, checked both ways.
// Plain data (PCL clouds, std::vector); the forest is OpenCV's cv::ml::RTrees behind an opaque handle.
#pragma once

#include <smx/ecsad/ecsad_estimation.h>

#include <memory>
#include <string>
#include <vector>

namespace smx::ecsad {

struct SuppressionParams
{
    // Section 5: "determining the 20 closest edge points to a potential edge".
    int neighbours = 20;
    // Eq. 2: angle(d_C, p_N - p_C) > 3/8 pi, "points on the same line do not suppress each other".
    float collinearity_angle = 3.0f / 8.0f * 3.14159265f;
    // Eq. 3: angle(d_C, d_N) < pi / 4, "orthogonal edges do not suppress each other".
    float direction_angle = 3.14159265f / 4.0f;
    // The points taking part ("potential edges"): confidence above this.
    float min_confidence = 0;
};

// Section 4: "determining the ten closest points to the edge point in question and averaging the edge
// confidences" (the point itself among them). Throws std::invalid_argument when sizes differ.
std::vector<float> smoothConfidences(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& confidence,
                                     int neighbours = 10);
// The same from the closest points ECSAD kept (EstimationParams::keep_nearest >= neighbours): no second
// search; a point with fewer points than that within the support radius averages over those. Falls back
// to the search above when the cloud kept fewer.
std::vector<float> smoothConfidences(const EcsadCloud& cloud, const std::vector<float>& confidence, int neighbours = 10);

// Section 5: the points that survive non-maximum suppression. p_C suppresses p_N when c(p_C) > c(p_N)
// (eq. 1), angle(d_C, p_N - p_C) > collinearity_angle (eq. 2) and angle(d_C, d_N) < direction_angle
// (eq. 3); directions are lines (d and -d alike). "We check (1)-(3) bidirectionally, i.e., if a neighbor
// point suppresses the center point, the center point is discarded."
std::vector<bool> suppressNonMaxima(const pcl::PointCloud<pcl::PointXYZ>& points, const std::vector<float>& confidence,
                                    const std::vector<Eigen::Vector3f>& directions, const SuppressionParams& params = {});

// Section 6.1's baseline: lambda_0 / (lambda_0 + lambda_1 + lambda_2) of the scatter matrix within radius
// (lambda_0 the smallest; Pauly et al.'s surface variation), per point; 0 where fewer than 3 neighbours.
std::vector<float> surfaceVariation(const pcl::PointCloud<pcl::PointXYZ>& points, float radius);
// The multi-scale curvature baseline: the mean of the surface variation over radii r, 1.5 r, 2 r, 2.5 r
// (Pauly et al. 2003's multi-scale classification, summed over scales).
std::vector<float> multiScaleSurfaceVariation(const pcl::PointCloud<pcl::PointXYZ>& points, float radius);

// Section 4: "an RF with 30 trees and a maximum tree depth of 15"; "the output edge confidence at a
// feature point is then simply given by the number of trees in the RF that classify the feature as an
// edge".
struct ForestParams
{
    int trees = 30;
    int max_depth = 15;
    int min_sample_count = 10;
    // Features tried at each split; 0: sqrt of the feature count (OpenCV's default).
    int active_variables = 0;
    int seed = 1;
};

class EdgeForest
{
  public:
    EdgeForest();
    ~EdgeForest();
    EdgeForest(EdgeForest&&) noexcept;
    EdgeForest& operator=(EdgeForest&&) noexcept;

    // Rows of `features` (all of one length) with labels 1 (edge) and 0 (non-edge). Throws
    // std::invalid_argument for empty or ragged input or labels other than 0 and 1.
    void train(const std::vector<std::vector<float>>& features, const std::vector<int>& labels,
               const ForestParams& params = {});
    bool trained() const;
    int featureCount() const;
    int treeCount() const;
    // The number of trees voting edge, per row. Throws std::invalid_argument for a wrong row length.
    std::vector<float> edgeVotes(const std::vector<std::vector<float>>& features) const;
    // The same by OpenCV's RTrees::getVotes (edgeVotes walks the trees itself, ten times faster); for tests.
    std::vector<float> openCvVotes(const std::vector<std::vector<float>>& features) const;
    // OpenCV's YAML/XML model file; load throws std::runtime_error "<path>: <what>".
    void save(const std::string& path) const;
    void load(const std::string& path);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// Section 4: per point of an ECSAD cloud, the trees voting edge for its canonical values (0 where it has
// no descriptor).
std::vector<float> forestConfidences(const EcsadCloud& cloud, const EdgeForest& forest);

// The EdgeDetector's pipeline on one cloud: ECSAD at every down-sampled point, the confidence from the
// forest (when given) or the ECSAD curvature, smoothed over the ten closest points, the candidates above
// min_confidence, thinned by non-maximum suppression.
struct DetectorParams
{
    EstimationParams estimation; // 4 mm, 20 mm, viewpoint at the camera
    int smoothing_neighbours = 10; // section 4; 0 or 1: no smoothing
    bool suppress = true;          // section 5
    SuppressionParams suppression;
    // Candidates: confidence above this; negative: half the trees for the forest, 0.05 for the curvature.
    float min_confidence = -1;
};

struct DetectedEdges
{
    pcl::PointCloud<pcl::PointXYZ> points;  // the edge points kept
    std::vector<Eigen::Vector3f> directions; // ECSAD's x at each
    std::vector<float> confidences;
    size_t sampled = 0; // points after down-sampling
    float min_confidence = 0;
    double seconds = 0;
};

// Throws std::invalid_argument when the forest expects another feature count than ECSAD's.
DetectedEdges detectEdges(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const DetectorParams& params,
                          const EdgeForest* forest);

} // namespace smx::ecsad
