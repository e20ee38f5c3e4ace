#include <smx/multiview/relations.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::multiview {

namespace {

int binOf(float value, float lo, float hi, int bins)
{
    const int b = static_cast<int>(std::floor((value - lo) / (hi - lo) * static_cast<float>(bins)));
    return std::clamp(b, 0, bins - 1);
}

void normalize(std::vector<float>& h)
{
    double s = 0;
    for (float v : h)
        s += v;
    if (s > 0)
        for (float& v : h)
            v = static_cast<float>(v / s);
}

} // namespace

float angleRelation(const Textlet& a, const Textlet& b)
{
    const float c = std::clamp(a.normal.normalized().dot(b.normal.normalized()), -1.0f, 1.0f);
    return std::acos(c) * 180.0f / 3.14159265f; // R_a = angle(n_i, n_j)
}

float distanceRelation(const Textlet& a, const Textlet& b)
{
    return (a.position - b.position).norm(); // R_d = |p_i - p_j|
}

float normalDistanceRelation(const Textlet& a, const Textlet& b)
{
    // R_nd = min((p_j - p_i) . n_i, (p_i - p_j) . n_j)
    return std::min((b.position - a.position).dot(a.normal), (a.position - b.position).dot(b.normal));
}

float l1Distance(const std::vector<float>& a, const std::vector<float>& b)
{
    if (a.size() != b.size())
        throw std::invalid_argument("L1 distance of " + std::to_string(a.size()) + " and " + std::to_string(b.size()) + " bins");
    float s = 0;
    for (size_t i = 0; i < a.size(); ++i)
        s += std::abs(a[i] - b[i]);
    return s;
}

const char* cueName(Cue cue)
{
    return cue == Cue::Shape ? "shape" : cue == Cue::Color ? "colour" : "combined";
}

std::vector<float> Signature::features(Cue cue) const
{
    if (cue == Cue::Shape) return shape;
    if (cue == Cue::Color) return color;
    std::vector<float> f = shape;
    f.insert(f.end(), color.begin(), color.end());
    return f;
}

void smoothHistogram(std::vector<float>& h, const std::vector<int>& dims, float sigma)
{
    size_t total = 1;
    for (int d : dims) {
        if (d < 1) throw std::invalid_argument("histogram dimension of " + std::to_string(d) + " bins");
        total *= static_cast<size_t>(d);
    }
    if (total != h.size())
        throw std::invalid_argument("histogram of " + std::to_string(h.size()) + " bins for dimensions totalling " +
                                    std::to_string(total));
    if (!(sigma > 0)) return; // no smoothing
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    std::vector<float> kernel(static_cast<size_t>(2 * radius + 1));
    for (int k = -radius; k <= radius; ++k)
        kernel[static_cast<size_t>(k + radius)] = std::exp(-0.5f * static_cast<float>(k * k) / (sigma * sigma));
    std::vector<float> out(h.size());
    size_t stride = total;
    for (int d : dims) {
        stride /= static_cast<size_t>(d); // the distance between neighbours along this dimension
        for (size_t i = 0; i < h.size(); ++i) {
            const int at = static_cast<int>((i / stride) % static_cast<size_t>(d));
            double s = 0, w = 0;
            for (int k = -radius; k <= radius; ++k) {
                const int j = at + k;
                if (j < 0 || j >= d) continue;
                const float kw = kernel[static_cast<size_t>(k + radius)];
                s += kw * h[i + static_cast<size_t>(static_cast<long>(k) * static_cast<long>(stride))];
                w += kw;
            }
            out[i] = static_cast<float>(s / w);
        }
        h.swap(out);
    }
}

Signature signature(const std::vector<Textlet>& textlets, const HistogramParams& p)
{
    if (textlets.size() < 2)
        throw std::invalid_argument("an object signature needs two textlets or more, not " + std::to_string(textlets.size()));
    if (p.shape_bins < 1 || p.color_bins < 1 || !(p.max_distance > 0))
        throw std::invalid_argument("histogram bins must be positive and max_distance above 0");
    Signature s;
    s.textlets = static_cast<int>(textlets.size());
    const int nb = p.shape_bins, cb = p.color_bins;
    s.shape.assign(static_cast<size_t>(nb * nb), 0.0f);
    s.color.assign(static_cast<size_t>(3 * cb), 0.0f);
    std::vector<Eigen::Vector3f> lab;
    lab.reserve(textlets.size());
    for (const Textlet& t : textlets)
        lab.push_back(srgbToLab(t.color));
    // Eq. 5: every pair once (the relations are symmetric; the normalized histograms are those of all
    // N (N - 1) ordered pairs).
    for (size_t i = 0; i < textlets.size(); ++i)
        for (size_t j = i + 1; j < textlets.size(); ++j) {
            const int a = binOf(angleRelation(textlets[i], textlets[j]), 0, 180, nb);
            const int d = binOf(distanceRelation(textlets[i], textlets[j]), 0, p.max_distance, nb);
            s.shape[static_cast<size_t>(a * nb + d)] += 1; // eq. 6 with D = 2
            const Eigen::Vector3f c = 0.5f * (lab[i] + lab[j]); // the colour relation: the average
            s.color[static_cast<size_t>(binOf(c.x(), 0, 100, cb))] += 1;
            s.color[static_cast<size_t>(cb + binOf(c.y(), -100, 100, cb))] += 1;
            s.color[static_cast<size_t>(2 * cb + binOf(c.z(), -100, 100, cb))] += 1;
        }
    smoothHistogram(s.shape, {nb, nb}, p.shape_sigma); // eq. 7
    std::vector<float> channel(static_cast<size_t>(cb));
    for (int k = 0; k < 3; ++k) {
        std::copy(s.color.begin() + k * cb, s.color.begin() + (k + 1) * cb, channel.begin());
        smoothHistogram(channel, {cb}, p.color_sigma);
        normalize(channel);
        std::copy(channel.begin(), channel.end(), s.color.begin() + k * cb);
    }
    normalize(s.shape);
    return s;
}

} // namespace smx::multiview
