#include <smx/ecsad/descriptor.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::ecsad {

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kTwoPi = 2 * kPi;

// Index of the first bin of radial level l: 6 (0 + 1 + ... + l) for 6 bins at the first level.
size_t levelOffset(const EcsadParams& p, int level)
{
    return static_cast<size_t>(p.first_level_azimuth_bins) * static_cast<size_t>(level) *
           static_cast<size_t>(level + 1) / 2;
}

// The azimuth bin of angle phi (radians, any range) at a level with n bins.
int azimuthBinOf(float phi, int n)
{
    float a = phi;
    if (!(a > -kTwoPi && a < kTwoPi)) a = std::fmod(a, kTwoPi); // fmod leaves |phi| < 2 pi as it is
    if (a < 0) a += kTwoPi;
    const int b = static_cast<int>(std::floor(a / (kTwoPi / static_cast<float>(n))));
    return std::min(std::max(b, 0), n - 1);
}

float binCentre(int bin, int n)
{
    return (static_cast<float>(bin) + 0.5f) * kTwoPi / static_cast<float>(n);
}

LocalFrame rotatedAboutZ(const LocalFrame& f, const Eigen::Vector2f& direction)
{
    LocalFrame r = f;
    r.x = (direction.x() * f.x + direction.y() * f.y).normalized();
    r.y = f.z.cross(r.x).normalized();
    return r;
}

float mean(const std::vector<float>& v)
{
    float s = 0;
    for (float x : v)
        s += x;
    return v.empty() ? 0 : s / static_cast<float>(v.size());
}

// A support point in the frame's polar terms: its radial level, its azimuth from x toward y and its angle
// to z. A flip of y and z mirrors the azimuth and turns the angle to pi - angle; a rotation about z
// shifts the azimuth; so the trigonometry is done once per point and the bins are recounted per frame.
struct Polar
{
    int level;
    float phi;
    float angle;
};

std::vector<Polar> polar(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support, float radius,
                         const LocalFrame& frame, const EcsadParams& p)
{
    std::vector<Polar> out;
    out.reserve(support.size());
    for (const auto& q : support) {
        const Eigen::Vector3f v = q - center;
        const float r = v.norm();
        if (!(r > 0) || r >= radius) continue;
        // Section 3: the radial component "given by the norm of this vector"; equal radial steps, so that
        // each bin has about the same circumference (6 (l + 1) bins on a circle of radius ~ (l + 1)).
        const int level = std::min(p.radial_levels - 1, static_cast<int>(r / radius * p.radial_levels));
        // The azimuth: "the relative angle between this vector and the x-axis, measured in the tangent
        // plane of the normal vector"; "the relative angle between the surface normal and the direction
        // vector to each point".
        const float c = std::max(-1.0f, std::min(1.0f, frame.z.dot(v) / r));
        out.push_back({level, std::atan2(v.dot(frame.y), v.dot(frame.x)), std::acos(c)});
    }
    return out;
}

// The bins of polar points, with the azimuth mirrored (y negated) and/or shifted by -offset, the angle
// turned to pi - angle when mirrored (z negated).
void accumulate(const std::vector<Polar>& pts, bool mirrored, float offset, const EcsadParams& p, BinAngles& b)
{
    b.angle.assign(binCount(p), 0.0f); // reused between calls: no allocation after the first
    b.count.assign(binCount(p), 0);
    for (const Polar& q : pts) {
        const float phi = (mirrored ? -q.phi : q.phi) - offset;
        const size_t bin = levelOffset(p, q.level) + static_cast<size_t>(azimuthBinOf(phi, azimuthBins(p, q.level)));
        b.angle[bin] += mirrored ? kPi - q.angle : q.angle;
        ++b.count[bin];
    }
    for (size_t i = 0; i < b.angle.size(); ++i)
        if (b.count[i] > 0) b.angle[i] /= static_cast<float>(b.count[i]); // averaged per bin
}

} // namespace

void checkParams(const EcsadParams& p)
{
    if (p.radial_levels < 1)
        throw std::invalid_argument("ECSAD radial_levels " + std::to_string(p.radial_levels) + " is below 1");
    if (p.first_level_azimuth_bins < 2 || p.first_level_azimuth_bins % 2 != 0)
        throw std::invalid_argument("ECSAD first_level_azimuth_bins " + std::to_string(p.first_level_azimuth_bins) +
                                    " is not an even number of at least 2 (bins are summed in opposing pairs)");
}

int azimuthBins(const EcsadParams& p, int level)
{
    return p.first_level_azimuth_bins * (level + 1); // section 3: "six azimuth bins per radial level" more
}

size_t binCount(const EcsadParams& p)
{
    return levelOffset(p, p.radial_levels);
}

size_t descriptorSize(const EcsadParams& p)
{
    return binCount(p) / 2;
}

LocalFrame scatterFrame(const std::vector<Eigen::Vector3f>& support)
{
    if (support.size() < 3)
        throw std::invalid_argument("ECSAD reference frame from " + std::to_string(support.size()) +
                                    " points (at least 3)");
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& q : support)
        centroid += q.cast<double>();
    centroid /= static_cast<double>(support.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const auto& q : support) {
        const Eigen::Vector3d d = q.cast<double>() - centroid;
        scatter += d * d.transpose();
    }
    // Section 3: "the direction and normal along the eigenvectors corresponding to the largest and
    // smallest eigenvalues"; the y-axis "by their cross product". Eigenvalues come in increasing order.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
    LocalFrame f;
    f.x = eig.eigenvectors().col(2).cast<float>().normalized();
    f.z = eig.eigenvectors().col(0).cast<float>().normalized();
    f.y = f.z.cross(f.x).normalized();
    return f;
}

BinAngles binAngles(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support, float radius,
                    const LocalFrame& frame, const EcsadParams& p)
{
    checkParams(p);
    BinAngles b;
    accumulate(polar(center, support, radius, frame, p), false, 0, p, b);
    return b;
}

void interpolateEmptyBins(BinAngles& b, const EcsadParams& p)
{
    checkParams(p);
    if (b.angle.size() != binCount(p) || b.count.size() != binCount(p))
        throw std::invalid_argument("ECSAD bins: " + std::to_string(b.angle.size()) + " angles for " +
                                    std::to_string(binCount(p)) + " bins");
    std::vector<float> filled;
    filled.reserve(static_cast<size_t>(azimuthBins(p, p.radial_levels - 1)));
    for (int l = 0; l < p.radial_levels; ++l) { // "starts from the center and moves outwards"
        const int n = azimuthBins(p, l);
        const size_t off = levelOffset(p, l);
        filled.assign(b.angle.begin() + static_cast<std::ptrdiff_t>(off),
                      b.angle.begin() + static_cast<std::ptrdiff_t>(off + static_cast<size_t>(n)));
        for (int i = 0; i < n; ++i) {
            if (b.count[off + static_cast<size_t>(i)] > 0) continue;
            const float theta = binCentre(i, n);
            // One at the lower level (already assigned, measured or interpolated); "at the first radial
            // level, the bin angle at a lower radial level defined as zero".
            float s = l == 0 ? 0.0f : b.angle[levelOffset(p, l - 1) + static_cast<size_t>(azimuthBinOf(theta, azimuthBins(p, l - 1)))];
            int k = 1;
            // Two next to it at the same level, and the two closest at the higher level: only with points.
            const auto add = [&](size_t index) {
                if (b.count[index] > 0) {
                    s += b.angle[index];
                    ++k;
                }
            };
            add(off + static_cast<size_t>((i + n - 1) % n));
            add(off + static_cast<size_t>((i + 1) % n));
            if (l + 1 < p.radial_levels) {
                const int m = azimuthBins(p, l + 1);
                // The two bins of level l + 1 whose centres are nearest to this bin's centre.
                const int below = static_cast<int>(std::floor(theta / (kTwoPi / static_cast<float>(m)) - 0.5f));
                add(levelOffset(p, l + 1) + static_cast<size_t>((below + m) % m));
                add(levelOffset(p, l + 1) + static_cast<size_t>((below + 1 + m) % m));
            }
            filled[static_cast<size_t>(i)] = s / static_cast<float>(k);
        }
        std::copy(filled.begin(), filled.end(), b.angle.begin() + static_cast<std::ptrdiff_t>(off));
    }
}

std::vector<float> angleSums(const BinAngles& b, const EcsadParams& p)
{
    checkParams(p);
    std::vector<float> sums;
    sums.reserve(descriptorSize(p));
    for (int l = 0; l < p.radial_levels; ++l) {
        const int n = azimuthBins(p, l);
        const size_t off = levelOffset(p, l);
        for (int i = 0; i < n / 2; ++i) // "opposing spatial bins ... separated by an azimuth angle of pi"
            sums.push_back(b.angle[off + static_cast<size_t>(i)] + b.angle[off + static_cast<size_t>(i + n / 2)]);
    }
    return sums;
}

AngleMap angleMap(const std::vector<float>& sums, const EcsadParams& p)
{
    checkParams(p);
    if (sums.size() != descriptorSize(p))
        throw std::invalid_argument("ECSAD angle map of " + std::to_string(sums.size()) + " sums, expected " +
                                    std::to_string(descriptorSize(p)));
    // Section 3: "treating the sum of angle entries as a local 2D map, where each entry equals the angle
    // measurement weighted by the radial component" -- the measurement as its departure from a plane's pi.
    // rho and (cos, sin) of each bin pair's first centre: the same for every point of given parameters.
    struct Direction
    {
        double rho;
        Eigen::Vector2d unit;
    };
    const auto directions = [](const EcsadParams& q) {
        std::vector<Direction> d;
        for (int l = 0; l < q.radial_levels; ++l) {
            const int n = azimuthBins(q, l);
            const double rho = (l + 0.5) / q.radial_levels;
            for (int i = 0; i < n / 2; ++i) {
                const double theta = binCentre(i, n);
                d.push_back({rho, Eigen::Vector2d(std::cos(theta), std::sin(theta))});
            }
        }
        return d;
    };
    static const EcsadParams defaults;
    static const std::vector<Direction> default_directions = directions(defaults);
    const bool is_default = p.radial_levels == defaults.radial_levels &&
                            p.first_level_azimuth_bins == defaults.first_level_azimuth_bins;
    const std::vector<Direction> other = is_default ? std::vector<Direction>() : directions(p);
    const std::vector<Direction>& dir = is_default ? default_directions : other;
    Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
    for (size_t k = 0; k < sums.size(); ++k) {
        const Eigen::Vector2d m = (kPi - sums[k]) * dir[k].rho * dir[k].unit;
        c += m * m.transpose();
    }
    c /= static_cast<double>(sums.size());
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(c);
    AngleMap a;
    // "the edge direction will now be better approximated by the in-plane eigenvector of the smallest
    // eigenvalue"; "the biggest eigenvalue ... provides a good estimate of the local curvature".
    a.edge_direction = eig.eigenvectors().col(0).cast<float>().normalized();
    a.smallest_eigenvalue = static_cast<float>(eig.eigenvalues()(0));
    a.largest_eigenvalue = static_cast<float>(eig.eigenvalues()(1));
    return a;
}

std::vector<float> describeInFrame(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support,
                                   float radius, const LocalFrame& frame, const EcsadParams& p)
{
    BinAngles b = binAngles(center, support, radius, frame, p);
    interpolateEmptyBins(b, p);
    return angleSums(b, p);
}

Ecsad describe(const Eigen::Vector3f& center, const std::vector<Eigen::Vector3f>& support, float radius,
               const EcsadParams& p)
{
    if (!(radius > 0)) throw std::invalid_argument("ECSAD support radius " + std::to_string(radius) + " is not positive");
    checkParams(p);
    Ecsad d;
    d.frame = scatterFrame(support);
    const std::vector<Polar> pts = polar(center, support, radius, d.frame, p);
    BinAngles b;
    const auto sums = [&](bool mirrored, float offset) {
        accumulate(pts, mirrored, offset, p, b);
        interpolateEmptyBins(b, p);
        return angleSums(b, p);
    };
    d.values = sums(false, 0);
    // Section 3: concave when "the average of the sum of angles defined above is larger than pi": "we
    // negate the y- and z-axis of the LRF".
    if (mean(d.values) > kPi) {
        d.concave_flipped = true;
        d.frame.y = -d.frame.y;
        d.frame.z = -d.frame.z;
        d.values = sums(true, 0);
    }
    // "We rotate the LRF around the z-axis to coincide with the updated x-axis ... we now recompute all the
    // sum of angle measurements".
    const AngleMap map = angleMap(d.values, p);
    d.curvature = map.largest_eigenvalue;
    d.frame = rotatedAboutZ(d.frame, map.edge_direction);
    d.values = sums(d.concave_flipped, std::atan2(map.edge_direction.y(), map.edge_direction.x()));
    return d;
}

} // namespace smx::ecsad
