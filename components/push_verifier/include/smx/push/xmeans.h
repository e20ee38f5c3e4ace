// x-means clustering of the changed points into new hypotheses (Schiebener et al., section III-C,
// after Pelleg and Moore 2000: k-means for each k, scored by the Bayesian information criterion).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace smx::push {

struct XMeansParams
{
    int minClusters = 2;   // section III-C: "determining 2-5 clusters"
    int maxClusters = 5;
    int iterations = 30;   // Lloyd iterations per k
    uint32_t seed = 1;     // k-means++ initialisation
};

struct Clustering
{
    int k = 0;
    std::vector<int> assignment;            // per point, 0..k-1
    std::vector<Eigen::Vector3f> centres;
    double bic = 0;
};

// Chooses k in [minClusters, maxClusters] with the highest BIC. Fewer points than minClusters: k = 0.
Clustering xmeans(const std::vector<Eigen::Vector3f>& points, const XMeansParams& p = {});

// The BIC of a clustering under the identical spherical Gaussian model (Pelleg and Moore 2000, section 2.1).
double bicScore(const std::vector<Eigen::Vector3f>& points, const Clustering& c);

}  // namespace smx::push
