#include <smx/push_verifier/motion.h>
#include "point_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace smx::push_verifier {
namespace {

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
                         const PointGrid& grid, const Eigen::Isometry3f& initial, const MotionParams& p)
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
    PointGrid grid(after, p.gridCell);
    return icpOnGrid(before, validOnly(before, points), after, grid, initial, p);
}

namespace {

MotionEstimate estimateOnGrid(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after,
                              const PointGrid& grid, const std::vector<Eigen::Isometry3f>& initialGuesses,
                              const MotionParams& p)
{
    const std::vector<uint32_t> pts = sample(validOnly(before, h.points), p.maxIcpPoints);
    // Section IV-A: first from the original pose, then from the other initial estimates; the best kept.
    // Each start runs on a coarse sample first; only the best goes on with all the ICP points.
    MotionParams coarse = p;
    coarse.maxIterations = p.coarseIterations;
    const std::vector<uint32_t> few = sample(pts, p.coarseIcpPoints);
    MotionEstimate best = icpOnGrid(before, few, after, grid, Eigen::Isometry3f::Identity(), coarse);
    for (const Eigen::Isometry3f& guess : initialGuesses) {
        MotionEstimate e = icpOnGrid(before, few, after, grid, guess, coarse);
        if (e.score < best.score) best = e;
    }
    best = icpOnGrid(before, pts, after, grid, best.transform, p);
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

Verification verifyOnGrid(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after,
                          const PointGrid& grid, const ChangeResult& change,
                          const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p)
{
    Verification v;
    v.next.id = h.id;
    v.motion = estimateOnGrid(before, h, after, grid, initialGuesses, p);
    // Section IV-B, the three criteria.
    if (v.motion.motion < p.minMotion) {
        v.reason = "did not move";
        return v;
    }
    if (v.motion.meanDistance > p.maxMeanDistance) {
        v.reason = "no good match after the push";
        return v;
    }
    size_t inChanged = 0, relocalized = 0;
    std::vector<uint8_t> taken(after.size(), 0);
    for (size_t k = 0; k < h.points.size(); ++k) {
        const uint32_t i = h.points[k];
        if (i >= before.size() || !before.valid(i)) continue;
        float d = 0;
        const long j = grid.nearest(v.motion.transform * before.point(i), before.normalizedRgb(i),
                                    p.correspondenceRadius, p.maxColorDistanceM, d);
        if (j < 0) continue;
        ++relocalized;
        const bool changedAfter = change.changedAfter.empty() || change.changedAfter[size_t(j)];
        inChanged += changedAfter;
        // A point is verified when it matches well after the motion and lies in a changed region;
        // a point an earlier push confirmed need only match (it may sit where old and new place overlap).
        const bool changed = (change.changedBefore.empty() || change.changedBefore[i]) && changedAfter;
        if (d <= p.pointDistance && (changed || k < h.confirmed) && !taken[size_t(j)]) {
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
    // Region growing from the verified points through the changed region, extensionRadius per step,
    // at most extensionSteps steps away: the candidates the next push verifies or discards.
    const std::vector<uint8_t>& grow = change.appearedAfter.empty() ? change.changedAfter : change.appearedAfter;
    const bool tableKnown = p.tableUp.squaredNorm() > 0;
    auto bright = [&](uint32_t i) {
        return float(after.rgb[3 * i]) + after.rgb[3 * i + 1] + after.rgb[3 * i + 2] >= p.minBrightness;
    };
    auto sameColourOffTable = [&](uint32_t from, uint32_t j) {
        if (p.extensionColorDistance <= 0 || !bright(from) || !bright(j)) return false;
        if (tableKnown && (after.point(j) - p.tablePoint).dot(p.tableUp) < p.tableDistance) return false;
        return (after.normalizedRgb(j) - after.normalizedRgb(from)).norm() <= p.extensionColorDistance;
    };
    // Two floods from the verified points, each going on its own way only: through the changed region,
    // and by colour. Mixed, a flood could cross a unicoloured object and leave it through the changed
    // region of a neighbour that moved too, or enter a neighbour through a face of it that the push
    // uncovered and then spread over all of it by colour.
    enum class Way : uint8_t { Both, Change, Colour };
    struct Front
    {
        uint32_t point;
        Way way;
    };
    // The back-check: see MotionParams::backCheck.
    const Pinhole cam = p.backCheck && before.organized() ? fitPinhole(before) : Pinhole{};
    const Eigen::Isometry3f back = v.motion.transform.inverse();
    auto movedWith = [&](uint32_t j, int r) {
        uint32_t u = 0, w = 0;
        const Eigen::Vector3f q = back * after.point(j);
        if (!cam.project(q, before.width, before.height, u, w)) return true; // not seen before: unknown
        const float tol = std::max(p.backCheckDepth, 3.0f * kinectSigma(q.z()));
        const float b2 = float(after.rgb[3 * j]) + after.rgb[3 * j + 1] + after.rgb[3 * j + 2];
        for (int dv = -r; dv <= r; ++dv) {
            for (int du = -r; du <= r; ++du) {
                const long x = long(u) + du, y = long(w) + dv;
                if (x < 0 || y < 0 || x >= long(before.width) || y >= long(before.height)) return true;
                const size_t i = size_t(y) * before.width + size_t(x);
                if (!before.valid(i)) return true;
                const float z = before.xyz[3 * i + 2];
                if (z < q.z() - tol) {
                    if (du == 0 && dv == 0) return true; // something nearer hid it
                    continue;
                }
                if (z > q.z() + tol) continue;    // it would have been seen here, in front of what was
                const float b1 = float(before.rgb[3 * i]) + before.rgb[3 * i + 1] + before.rgb[3 * i + 2];
                if (b1 < p.minBrightness || b2 < p.minBrightness || p.extensionColorDistance <= 0) return true;
                if ((before.normalizedRgb(i) - after.normalizedRgb(j)).norm() <= 2.0f * p.extensionColorDistance)
                    return true;
            }
        }
        return false;
    };
    std::vector<Front> frontier;
    for (uint32_t k : v.verified) frontier.push_back({k, Way::Both});
    for (int step = 0; step < p.extensionSteps && !frontier.empty(); ++step) {
        std::vector<Front> next;
        for (const Front& f : frontier) {
            grid.forEachWithin(after.point(f.point), p.extensionRadius, [&](uint32_t j) {
                if (taken[j]) return;
                Way way;
                if (f.way != Way::Colour && (grow.empty() || grow[j]))
                    way = Way::Change;
                else if (f.way != Way::Change && sameColourOffTable(f.point, j))
                    way = Way::Colour;
                else
                    return;
                const int r = int(std::ceil(cam.fx * p.backCheckRadius / after.point(j).z()));
                if (cam.ok && !movedWith(j, r)) return;
                taken[j] = 1;
                next.push_back({j, way});
                v.candidates.push_back(j);
            });
        }
        frontier = std::move(next);
    }
    v.next.points = v.verified;
    v.next.confirmed = v.verified.size();
    v.next.points.insert(v.next.points.end(), v.candidates.begin(), v.candidates.end());
    return v;
}

}  // namespace

MotionEstimate estimateMotion(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after,
                              const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p)
{
    return MotionEstimator(after, p).estimate(before, h, initialGuesses);
}

Verification verify(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after, const ChangeResult& change,
                    const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p)
{
    return MotionEstimator(after, p).verify(before, h, change, initialGuesses);
}

MotionEstimator::MotionEstimator(const RgbdCloud& after, const MotionParams& p)
    : after_(after), params_(p), grid_(std::make_unique<PointGrid>(after, p.gridCell))
{
}

MotionEstimator::~MotionEstimator() = default;

MotionEstimate MotionEstimator::estimate(const RgbdCloud& before, const Hypothesis& h,
                                         const std::vector<Eigen::Isometry3f>& initialGuesses) const
{
    return estimateOnGrid(before, h, after_, *grid_, initialGuesses, params_);
}

Verification MotionEstimator::verify(const RgbdCloud& before, const Hypothesis& h, const ChangeResult& change,
                                     const std::vector<Eigen::Isometry3f>& initialGuesses) const
{
    return verifyOnGrid(before, h, after_, *grid_, change, initialGuesses, params_);
}

}  // namespace smx::push_verifier
