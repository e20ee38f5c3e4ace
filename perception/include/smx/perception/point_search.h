// Searches in a cloud's points one query at a time, for loops that are parallel already. PCL's
// KdTreeFLANN goes through FLANN's batch search, which opens an OpenMP region for every single query
// (measured: most of a RANSAC run's time in thread start-up and futex calls). This is the same tree (FLANN's
// single k-d tree, 15 points a leaf) searched with the same result sets, so the neighbours come in the same
// order as from KdTreeFLANN (unsorted radius searches: the tree's order) and the results are identical.
// Header only (target smx_perception_search): ECSAD's edges and pose estimation, the shape data set.
#pragma once

#include <flann/algorithms/dist.h>
#include <flann/algorithms/kdtree_single_index.h>
#include <flann/util/result_set.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <algorithm>
#include <memory>
#include <vector>

namespace smx::perception {

class PointSearch
{
public:
    // The points must be finite (as KdTreeFLANN's, which would drop the others).
    explicit PointSearch(const pcl::PointCloud<pcl::PointXYZ>& cloud)
    {
        xyz_.reserve(3 * cloud.size());
        for (const auto& p : cloud.points)
            xyz_.insert(xyz_.end(), {p.x, p.y, p.z});
        if (cloud.empty()) return;
        tree_ = std::make_unique<Tree>(flann::Matrix<float>(xyz_.data(), cloud.size(), 3), flann::KDTreeSingleIndexParams(15));
        tree_->buildIndex();
    }

    // Every point within `radius` of q, in the tree's order (KdTreeFLANN's unsorted radiusSearch).
    void radius(const Eigen::Vector3f& q, float radius, std::vector<int>& index, std::vector<float>& sqr_distance) const
    {
        index.clear();
        sqr_distance.clear();
        if (!tree_) return;
        flann::RadiusResultSet<float> found(radius * radius);
        tree_->findNeighbors(found, q.data(), params_);
        const size_t n = found.size();
        ids_.resize(n);
        sqr_distance.resize(n);
        if (n > 0) found.copy(ids_.data(), sqr_distance.data(), n, false);
        index.assign(ids_.begin(), ids_.end());
    }

    // The k closest points to q, closest first (KdTreeFLANN's nearestKSearch; k at most the cloud's size).
    void nearest(const Eigen::Vector3f& q, int k, std::vector<int>& index, std::vector<float>& sqr_distance) const
    {
        index.clear();
        sqr_distance.clear();
        const size_t n = std::min(static_cast<size_t>(std::max(k, 0)), xyz_.size() / 3);
        if (!tree_ || n == 0) return;
        flann::KNNSimpleResultSet<float> found(n); // FLANN's choice up to 250 neighbours
        tree_->findNeighbors(found, q.data(), params_);
        const size_t m = std::min(found.size(), n);
        ids_.resize(m);
        sqr_distance.resize(m);
        if (m > 0) found.copy(ids_.data(), sqr_distance.data(), m, true);
        index.assign(ids_.begin(), ids_.end());
    }

    // The closest point within `radius` of q, or -1 (KdTreeFLANN's radiusSearch with max_nn 1).
    int closestWithin(const Eigen::Vector3f& q, float radius) const
    {
        if (!tree_) return -1;
        flann::KNNRadiusResultSet<float> found(radius * radius, 1);
        tree_->findNeighbors(found, q.data(), params_);
        if (found.size() == 0) return -1;
        size_t id = 0;
        float d2 = 0;
        found.copy(&id, &d2, 1, true);
        return static_cast<int>(id);
    }

private:
    using Tree = flann::KDTreeSingleIndex<flann::L2_Simple<float>>;
    std::vector<float> xyz_;
    std::unique_ptr<Tree> tree_;
    flann::SearchParams params_{-1, 0.0f, false};
    static thread_local std::vector<size_t> ids_;
};

inline thread_local std::vector<size_t> PointSearch::ids_;

} // namespace smx::perception
