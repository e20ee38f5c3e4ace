#include <smx/push_verifier/initial_poses.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

namespace smx::push_verifier {
namespace {

// The histogram bin of point i (normalized r and g), or -1 when it is too dark to have a colour.
int binOf(const RgbdCloud& c, size_t i, const HistogramGuessParams& p)
{
    const float sum = float(c.rgb[3 * i]) + c.rgb[3 * i + 1] + c.rgb[3 * i + 2];
    if (sum < p.minBrightness) return -1;
    const Eigen::Vector3f n = c.normalizedRgb(i);
    const int r = std::min(p.bins - 1, int(n.x() * float(p.bins)));
    const int g = std::min(p.bins - 1, int(n.y() * float(p.bins)));
    return r * p.bins + g;
}

struct Cell
{
    std::vector<float> histogram;
    Eigen::Vector3f sum = Eigen::Vector3f::Zero(); // of the points whose bin the hypothesis has
    size_t matching = 0;
    size_t count = 0;
};

} // namespace

std::vector<Eigen::Isometry3f> colourHistogramGuesses(const RgbdCloud& before, const Hypothesis& h,
                                                      const RgbdCloud& after, const ChangeResult& change,
                                                      const HistogramGuessParams& p)
{
    const size_t nb = size_t(p.bins * p.bins);
    std::vector<float> model(nb, 0.0f);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    size_t n = 0, coloured = 0;
    for (uint32_t i : h.points) {
        if (i >= before.size() || !before.valid(i)) continue;
        centroid += before.point(i);
        ++n;
        const int b = binOf(before, i, p);
        if (b < 0) continue;
        model[size_t(b)] += 1.0f;
        ++coloured;
    }
    if (n == 0 || coloured == 0) return {};
    centroid /= float(n);
    for (float& v : model) v /= float(coloured);
    float extent = 0;
    for (uint32_t i : h.points) {
        if (i < before.size() && before.valid(i)) extent = std::max(extent, (before.point(i) - centroid).norm());
    }
    const float cell = std::clamp(extent, p.minRegion, p.maxRegion);

    // The changed points of the new cloud in cells of the hypothesis's size.
    std::map<std::tuple<int, int, int>, Cell> cells;
    const std::vector<uint8_t>& where = change.changedAfter;
    for (size_t j = 0; j < after.size(); ++j) {
        if (!after.valid(j) || (!where.empty() && !where[j])) continue;
        const int b = binOf(after, j, p);
        if (b < 0) continue;
        const Eigen::Vector3f q = after.point(j);
        Cell& c = cells[{int(std::floor(q.x() / cell)), int(std::floor(q.y() / cell)), int(std::floor(q.z() / cell))}];
        if (c.histogram.empty()) c.histogram.assign(nb, 0.0f);
        c.histogram[size_t(b)] += 1.0f;
        ++c.count;
        if (model[size_t(b)] > 0) {
            c.sum += q;
            ++c.matching;
        }
    }
    // A region is a cell with its 26 neighbours; its similarity the histogram intersection (Swain and
    // Ballard) of the region's normalized histogram with the hypothesis's.
    struct Region
    {
        float similarity;
        Eigen::Vector3f centre;
        std::tuple<int, int, int> key;
    };
    std::vector<Region> regions;
    for (const auto& [key, c0] : cells) {
        std::vector<float> hist(nb, 0.0f);
        Eigen::Vector3f sum = Eigen::Vector3f::Zero();
        size_t count = 0, matching = 0;
        const auto [x, y, z] = key;
        for (int dz = -1; dz <= 1; ++dz)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    auto it = cells.find({x + dx, y + dy, z + dz});
                    if (it == cells.end()) continue;
                    for (size_t b = 0; b < nb; ++b) hist[b] += it->second.histogram[b];
                    sum += it->second.sum;
                    count += it->second.count;
                    matching += it->second.matching;
                }
        if (matching == 0 || c0.matching == 0) continue;
        float similarity = 0;
        for (size_t b = 0; b < nb; ++b) similarity += std::min(model[b], hist[b] / float(count));
        if (similarity >= p.minSimilarity) regions.push_back({similarity, sum / float(matching), key});
    }
    std::sort(regions.begin(), regions.end(), [](const Region& a, const Region& b) {
        return a.similarity != b.similarity ? a.similarity > b.similarity : a.key < b.key;
    });
    std::vector<Eigen::Isometry3f> guesses;
    std::vector<Eigen::Vector3f> taken;
    for (const Region& r : regions) {
        if (guesses.size() >= p.maxGuesses) break;
        if (std::any_of(taken.begin(), taken.end(), [&](const Eigen::Vector3f& t) { return (t - r.centre).norm() < cell; }))
            continue;
        taken.push_back(r.centre);
        Eigen::Isometry3f g = Eigen::Isometry3f::Identity();
        g.translate(r.centre - centroid);
        guesses.push_back(g);
    }
    return guesses;
}

} // namespace smx::push_verifier
