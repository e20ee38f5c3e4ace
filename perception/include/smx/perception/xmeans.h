// x-means clustering of the changed points into new hypotheses (Schiebener et al., section III-C,
// after Pelleg and Moore 2000: k-means for each k, scored by the Bayesian information criterion).
// Generic in the dimension of the points, shared by two components: 3-D points in push_verifier
// (session.cpp), 2-D optical flow vectors in collision (Schiebener, Vahrenkamp, Asfour, section III-C).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace smx::perception {

struct XMeansParams
{
    int minClusters = 2;   // section III-C: "determining 2-5 clusters"
    int maxClusters = 5;
    int iterations = 30;   // Lloyd iterations per k
    uint32_t seed = 1;     // k-means++ initialisation
};

template <int D> using PointOf = Eigen::Matrix<float, D, 1>;

template <int D> struct ClusteringOf
{
    int k = 0;
    std::vector<int> assignment;            // per point, 0..k-1
    std::vector<PointOf<D>> centres;
    double bic = 0;
};

using Clustering = ClusteringOf<3>;

// Chooses k in [minClusters, maxClusters] with the highest BIC. Fewer points than minClusters: k = 0.
// Instantiated for D = 2 and D = 3.
template <int D> ClusteringOf<D> xmeansOf(const std::vector<PointOf<D>>& points, const XMeansParams& p = {});

// The BIC of a clustering under the identical spherical Gaussian model (Pelleg and Moore 2000, section 2.1),
// with M = D dimensions.
template <int D> double bicScoreOf(const std::vector<PointOf<D>>& points, const ClusteringOf<D>& c);

extern template ClusteringOf<2> xmeansOf<2>(const std::vector<PointOf<2>>&, const XMeansParams&);
extern template ClusteringOf<3> xmeansOf<3>(const std::vector<PointOf<3>>&, const XMeansParams&);
extern template double bicScoreOf<2>(const std::vector<PointOf<2>>&, const ClusteringOf<2>&);
extern template double bicScoreOf<3>(const std::vector<PointOf<3>>&, const ClusteringOf<3>&);

// The 3-D forms used by the push verification.
inline Clustering xmeans(const std::vector<Eigen::Vector3f>& points, const XMeansParams& p = {})
{
    return xmeansOf<3>(points, p);
}
inline double bicScore(const std::vector<Eigen::Vector3f>& points, const Clustering& c)
{
    return bicScoreOf<3>(points, c);
}

}  // namespace smx::perception
