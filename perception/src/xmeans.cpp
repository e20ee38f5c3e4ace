#include <smx/perception/xmeans.h>

#include <cmath>
#include <limits>
#include <random>

namespace smx::perception {
namespace {

// k-means++ seeding, then Lloyd iterations.
template <int D> ClusteringOf<D> kmeans(const std::vector<PointOf<D>>& pts, int k, const XMeansParams& p)
{
    std::mt19937 rng(p.seed + uint32_t(k));
    ClusteringOf<D> c;
    c.k = k;
    c.centres.push_back(pts[std::uniform_int_distribution<size_t>(0, pts.size() - 1)(rng)]);
    std::vector<double> d2(pts.size());
    while (int(c.centres.size()) < k) {
        double total = 0;
        for (size_t i = 0; i < pts.size(); ++i) {
            double best = std::numeric_limits<double>::infinity();
            for (const auto& m : c.centres) best = std::min(best, double((pts[i] - m).squaredNorm()));
            d2[i] = best;
            total += best;
        }
        if (total <= 0) break;  // all points coincide with centres
        std::uniform_real_distribution<double> u(0, total);
        double r = u(rng);
        size_t pick = 0;
        while (pick + 1 < pts.size() && (r -= d2[pick]) > 0) ++pick;
        c.centres.push_back(pts[pick]);
    }
    c.k = int(c.centres.size());
    c.assignment.assign(pts.size(), 0);
    for (int it = 0; it < p.iterations; ++it) {
        bool moved = false;
        for (size_t i = 0; i < pts.size(); ++i) {
            int best = 0;
            for (int j = 1; j < c.k; ++j) {
                if ((pts[i] - c.centres[j]).squaredNorm() < (pts[i] - c.centres[best]).squaredNorm()) best = j;
            }
            moved = moved || best != c.assignment[i];
            c.assignment[i] = best;
        }
        std::vector<PointOf<D>> sum(c.k, PointOf<D>::Zero());
        std::vector<size_t> n(c.k, 0);
        for (size_t i = 0; i < pts.size(); ++i) {
            sum[c.assignment[i]] += pts[i];
            ++n[c.assignment[i]];
        }
        for (int j = 0; j < c.k; ++j) {
            if (n[j]) c.centres[j] = sum[j] / float(n[j]);
        }
        if (!moved && it > 0) break;
    }
    return c;
}

}  // namespace

template <int D> double bicScoreOf(const std::vector<PointOf<D>>& pts, const ClusteringOf<D>& c)
{
    const double R = double(pts.size()), K = c.k, M = D;
    if (R <= K) return -std::numeric_limits<double>::infinity();
    double sse = 0;
    std::vector<double> Rn(c.k, 0);
    for (size_t i = 0; i < pts.size(); ++i) {
        sse += (pts[i] - c.centres[c.assignment[i]]).squaredNorm();
        Rn[c.assignment[i]] += 1;
    }
    // Pelleg & Moore, section 2.1: the ML variance, sigma^2 = 1/(R - K) sum ||x_i - mu_(i)||^2 (per dimension)
    const double var = std::max(sse / (M * (R - K)), 1e-12);
    double logL = 0;
    for (double r : Rn) {
        if (r <= 0) continue;
        // l(D_n) = -R_n/2 log(2 pi) - R_n M/2 log(sigma^2) - (R_n - K)/2 + R_n log R_n - R_n log R
        logL += -r / 2 * std::log(2 * M_PI) - r * M / 2 * std::log(var) - (r - K) / 2 + r * std::log(r) - r * std::log(R);
    }
    const double params = (K - 1) + M * K + 1;  // class probabilities, centres, one variance
    return logL - params / 2 * std::log(R);
}

template <int D> ClusteringOf<D> xmeansOf(const std::vector<PointOf<D>>& points, const XMeansParams& p)
{
    ClusteringOf<D> best;
    if (int(points.size()) < p.minClusters) return best;
    best.bic = -std::numeric_limits<double>::infinity();
    for (int k = p.minClusters; k <= p.maxClusters && k <= int(points.size()); ++k) {
        ClusteringOf<D> c = kmeans<D>(points, k, p);
        c.bic = bicScoreOf<D>(points, c);
        if (c.bic > best.bic) best = std::move(c);
    }
    return best;
}

template ClusteringOf<2> xmeansOf<2>(const std::vector<PointOf<2>>&, const XMeansParams&);
template ClusteringOf<3> xmeansOf<3>(const std::vector<PointOf<3>>&, const XMeansParams&);
template double bicScoreOf<2>(const std::vector<PointOf<2>>&, const ClusteringOf<2>&);
template double bicScoreOf<3>(const std::vector<PointOf<3>>&, const ClusteringOf<3>&);

}  // namespace smx::perception
