#include <smx/push/motion.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace smx::push {
namespace {

// Valid points of a cloud in a uniform grid, for nearest neighbours under the combined distance.
class ColourGrid
{
  public:
    ColourGrid(const RgbdCloud& c, float cell) : cloud_(c), cell_(cell)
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

    // Whether any point with flag[i] set lies within `radius` of q.
    bool anyWithin(const Eigen::Vector3f& q, float radius, const std::vector<uint8_t>& flag) const
    {
        const Eigen::Vector3i k = cellOf(q);
        const int reach = int(std::ceil(radius / cell_));
        for (int dz = -reach; dz <= reach; ++dz)
            for (int dy = -reach; dy <= reach; ++dy)
                for (int dx = -reach; dx <= reach; ++dx) {
                    auto it = cells_.find(hash(k + Eigen::Vector3i(dx, dy, dz)));
                    if (it == cells_.end()) continue;
                    for (uint32_t i : it->second) {
                        if (flag[i] && (cloud_.point(i) - q).norm() <= radius) return true;
                    }
                }
        return false;
    }

  private:
    Eigen::Vector3i cellOf(const Eigen::Vector3f& p) const { return (p / cell_).array().floor().cast<int>(); }
    static int64_t hash(const Eigen::Vector3i& k)
    {
        return (int64_t(k.x()) * 73856093) ^ (int64_t(k.y()) * 19349663) ^ (int64_t(k.z()) * 83492791);
    }
    const RgbdCloud& cloud_;
    float cell_;
    std::unordered_map<int64_t, std::vector<uint32_t>> cells_;
};

std::vector<uint32_t> validOnly(const RgbdCloud& c, const std::vector<uint32_t>& pts)
{
    std::vector<uint32_t> out;
    for (uint32_t i : pts) {
        if (i < c.size() && c.valid(i)) out.push_back(i);
    }
    return out;
}

// At most n of the points, evenly spread over the list.
std::vector<uint32_t> sample(std::vector<uint32_t> pts, size_t n)
{
    if (pts.size() <= n || n == 0) return pts;
    std::vector<uint32_t> out;
    out.reserve(n);
    for (size_t k = 0; k < n; ++k) out.push_back(pts[k * pts.size() / n]);
    return out;
}

MotionEstimate icpOnGrid(const RgbdCloud& before, const std::vector<uint32_t>& pts, const RgbdCloud& after,
                         const ColourGrid& grid, const Eigen::Isometry3f& initial, const MotionParams& p)
{
    MotionEstimate e;
    e.transform = initial;
    double previous = std::numeric_limits<double>::infinity();
    Eigen::Matrix3Xd src(3, pts.size()), dst(3, pts.size());  // double: g++ 12 misreads Eigen's float SSE loads
    for (int it = 0; it < p.maxIterations; ++it) {
        size_t n = 0;
        double sum = 0;
        for (uint32_t i : pts) {
            const Eigen::Vector3f q = e.transform * before.point(i);
            float d = 0;
            const long j = grid.nearest(q, before.normalizedRgb(i), p.correspondenceRadius, p.maxColorDistanceM, d);
            if (j < 0) continue;
            src.col(long(n)) = before.point(i).cast<double>();
            dst.col(long(n)) = after.point(size_t(j)).cast<double>();
            sum += d;
            ++n;
        }
        e.matched = n;
        e.meanDistance = n ? sum / double(n) : std::numeric_limits<double>::infinity();
        e.score = (sum + double(pts.size() - n) * p.correspondenceRadius) / double(std::max<size_t>(pts.size(), 1));
        if (n < 3) break;
        // The rigid transform minimising the squared distances of the pairs (Umeyama 1991).
        const Eigen::Matrix4d t = Eigen::umeyama(src.leftCols(long(n)), dst.leftCols(long(n)), false);
        e.transform = Eigen::Isometry3f(t.cast<float>());
        if (previous - e.meanDistance < p.minImprovement * previous) break;
        previous = e.meanDistance;
    }
    e.motion = 0;
    for (uint32_t i : pts) e.motion = std::max(e.motion, (e.transform * before.point(i) - before.point(i)).norm());
    return e;
}

}  // namespace

MotionEstimate icp(const RgbdCloud& before, const std::vector<uint32_t>& points, const RgbdCloud& after,
                   const Eigen::Isometry3f& initial, const MotionParams& p)
{
    ColourGrid grid(after, p.gridCell);
    return icpOnGrid(before, validOnly(before, points), after, grid, initial, p);
}

MotionEstimate estimateMotion(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after,
                              const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p)
{
    ColourGrid grid(after, p.gridCell);
    const std::vector<uint32_t> pts = sample(validOnly(before, h.points), p.maxIcpPoints);
    // Section IV-A: first from the original pose, then from the other initial estimates; the best kept.
    MotionEstimate best = icpOnGrid(before, pts, after, grid, Eigen::Isometry3f::Identity(), p);
    for (const Eigen::Isometry3f& guess : initialGuesses) {
        MotionEstimate e = icpOnGrid(before, pts, after, grid, guess, p);
        if (e.score < best.score) best = e;
    }
    // Refinement on a reduced point set without those still far from their nearest neighbour.
    std::vector<uint32_t> inliers;
    for (uint32_t i : pts) {
        float d = 0;
        if (grid.nearest(best.transform * before.point(i), before.normalizedRgb(i), p.correspondenceRadius,
                         p.maxColorDistanceM, d) >= 0 &&
            d <= p.refineFactor * best.meanDistance)
            inliers.push_back(i);
    }
    if (inliers.size() >= 3) {
        MotionEstimate refined = icpOnGrid(before, inliers, after, grid, best.transform, p);
        float m = 0;  // the motion of the whole hypothesis, not only of the inliers
        for (uint32_t i : pts) m = std::max(m, (refined.transform * before.point(i) - before.point(i)).norm());
        refined.motion = m;
        return refined;
    }
    return best;
}

Verification verify(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after, const ChangeResult& change,
                    const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p)
{
    Verification v;
    v.next.id = h.id;
    v.motion = estimateMotion(before, h, after, initialGuesses, p);
    // Section IV-B, the three criteria.
    if (v.motion.motion < p.minMotion) {
        v.reason = "did not move";
        return v;
    }
    if (v.motion.meanDistance > p.maxMeanDistance) {
        v.reason = "no good match after the push";
        return v;
    }
    ColourGrid grid(after, p.gridCell);
    size_t inChanged = 0, relocalized = 0;
    std::vector<uint8_t> taken(after.size(), 0);
    for (uint32_t i : validOnly(before, h.points)) {
        float d = 0;
        const long j = grid.nearest(v.motion.transform * before.point(i), before.normalizedRgb(i),
                                    p.correspondenceRadius, p.maxColorDistanceM, d);
        if (j < 0) continue;
        ++relocalized;
        const bool changedAfter = change.changedAfter.empty() || change.changedAfter[size_t(j)];
        inChanged += changedAfter;
        // A point is verified when it matches well after the motion and lies in a changed region.
        const bool changedBefore = change.changedBefore.empty() || change.changedBefore[i];
        if (d <= p.pointDistance && changedBefore && changedAfter && !taken[size_t(j)]) {
            taken[size_t(j)] = 1;
            v.verified.push_back(uint32_t(j));
        }
    }
    if (relocalized == 0 || double(inChanged) / double(relocalized) < p.minChangedFraction) {
        v.reason = "relocalized outside the changed regions";
        v.verified.clear();
        return v;
    }
    v.accepted = true;
    // Extension: changed points of the new cloud close to verified ones become candidates.
    for (size_t j = 0; j < after.size(); ++j) {
        if (taken[j] || !after.valid(j) || (!change.changedAfter.empty() && !change.changedAfter[j])) continue;
        if (grid.anyWithin(after.point(j), p.extensionRadius, taken)) v.candidates.push_back(uint32_t(j));
    }
    v.next.points = v.verified;
    v.next.points.insert(v.next.points.end(), v.candidates.begin(), v.candidates.end());
    return v;
}

}  // namespace smx::push
