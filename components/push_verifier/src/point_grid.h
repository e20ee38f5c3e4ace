// A uniform grid over the valid points of a cloud, for neighbour queries (private to smx_push_verifier).
#pragma once

#include <smx/push_verifier/rgbd_cloud.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

namespace smx::push_verifier {

// nearest(): the combined distance of section IV-A (cartesian + colour, maxColour = 0: cartesian only).
class PointGrid
{
  public:
    PointGrid(const RgbdCloud& c, float cell) : cloud_(c), cell_(cell)
    {
        for (size_t i = 0; i < c.size(); ++i) {
            if (c.valid(i)) cells_[hash(cellOf(c.point(i)))].push_back(uint32_t(i));
        }
    }
    // Section IV-A: distance = cartesian + w * normalized-RGB distance, w scaled so that the largest
    // possible colour distance (sqrt 2) is worth maxColour metres. Returns the index or -1.
    long nearest(const Eigen::Vector3f& q, const Eigen::Vector3f& rgb, float radius, float maxColour,
                 float& dist) const
    {
        const float w = maxColour / std::sqrt(2.0f);
        long best = -1;
        dist = std::numeric_limits<float>::infinity();
        const Eigen::Vector3i k = cellOf(q);
        const int reach = int(std::ceil(radius / cell_));
        // Shells of cells around q, nearest first: a point in shell r + 1 is at least r cells away,
        // and the combined distance is never below the cartesian one, so the search stops there.
        for (int r = 0; r <= reach && !(best >= 0 && dist <= float(r) * cell_); ++r) {
            for (int dz = -r; dz <= r; ++dz)
                for (int dy = -r; dy <= r; ++dy)
                    for (int dx = -r; dx <= r; ++dx) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) continue;
                        auto it = cells_.find(hash(k + Eigen::Vector3i(dx, dy, dz)));
                        if (it == cells_.end()) continue;
                        for (uint32_t i : it->second) {
                            const float cart = (cloud_.point(i) - q).norm();
                            if (cart > radius || cart >= dist) continue;
                            const float d = cart + w * (cloud_.normalizedRgb(i) - rgb).norm();
                            if (d < dist) {
                                dist = d;
                                best = long(i);
                            }
                        }
                    }
        }
        return best;
    }

    // Calls fn(i) for every point within `radius` of q.
    template <class F>
    void forEachWithin(const Eigen::Vector3f& q, float radius, F fn) const
    {
        visitWithin(q, radius, [&](uint32_t i) {
            fn(i);
            return false;
        });
    }

    // Whether any point with flag[i] set lies within `radius` of q.
    bool anyWithin(const Eigen::Vector3f& q, float radius, const std::vector<uint8_t>& flag) const
    {
        return visitWithin(q, radius, [&](uint32_t i) { return flag[i] != 0; });
    }

  private:
    // Calls stop(i) for the points within `radius` of q until it returns true; returns whether it did.
    template <class F>
    bool visitWithin(const Eigen::Vector3f& q, float radius, F stop) const
    {
        const Eigen::Vector3i k = cellOf(q);
        const int reach = int(std::ceil(radius / cell_));
        for (int dz = -reach; dz <= reach; ++dz)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    auto it = cells_.find(hash(k + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (uint32_t i : it->second) {
                        if ((cloud_.point(i) - q).norm() <= radius && stop(i)) return true;
                    }
                }
        return false;
    }

    Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const { return (p / cell_).array().floor().cast<int>(); }
    static int64_t hash(const Eigen::Vector3i& k)
    {
        return (int64_t(k.x()) * 73856093) ^ (int64_t(k.y()) * 19349663) ^ (int64_t(k.z()) * 83492791);
    }
    const RgbdCloud& cloud_;
    float cell_;
    std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
};

}  // namespace smx::push_verifier
