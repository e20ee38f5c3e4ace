// Sections III-D to III-G: textlets of planes, the relations of known pairs, the histograms' pose
// invariance and size variance, the smoothing.
#include <smx/multiview/relations.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace smx::multiview;

namespace {

// Points on the faces of an axis-aligned box (sx, sy, sz m, centred at the origin), 2 mm apart, coloured.
std::vector<ColoredPoint> boxPoints(float sx, float sy, float sz, const Rgb& color)
{
    std::vector<ColoredPoint> out;
    const float step = 0.002f;
    const Eigen::Vector3f h(sx / 2, sy / 2, sz / 2);
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (float a = -h[u]; a <= h[u]; a += step)
                for (float b = -h[v]; b <= h[v]; b += step) {
                    Eigen::Vector3f p;
                    p[axis] = side * h[axis];
                    p[u] = a;
                    p[v] = b;
                    out.push_back({p, color});
                }
        }
    return out;
}

// The box's textlets from six cameras around it (each sees the faces toward it) when the box stands at
// `pose`: its points moved there with 0.5 mm noise, each camera's textlets from them, merged.
std::vector<Textlet> boxTextlets(float sx, float sy, float sz, const Rgb& color, const Eigen::Isometry3f& pose)
{
    std::vector<Textlet> all;
    std::mt19937 rng(7);
    std::normal_distribution<float> noise(0, 0.0005f);
    const auto pts = boxPoints(sx, sy, sz, color);
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            std::vector<ColoredPoint> seen;
            for (const auto& p : pts)
                if (std::abs(p.position[axis] - side * 0.5f * Eigen::Vector3f(sx, sy, sz)[axis]) < 1e-5f)
                    seen.push_back({pose * p.position + Eigen::Vector3f(noise(rng), noise(rng), noise(rng)), p.color});
            const auto t = extractTextlets(seen, pose * Eigen::Vector3f(side * Eigen::Vector3f::Unit(axis)));
            all.insert(all.end(), t.begin(), t.end());
        }
    return all;
}

} // namespace

TEST_CASE("relations: textlets of a box face are flat, its edges are not, normals face the camera")
{
    const auto pts = boxPoints(0.1f, 0.08f, 0.06f, Rgb(200, 30, 30));
    const auto t = extractTextlets(pts, Eigen::Vector3f(1, 1, 1));
    REQUIRE(t.size() > 50);
    size_t along_axes = 0;
    for (const Textlet& x : t) {
        along_axes += x.normal.cwiseAbs().maxCoeff() > 0.999f ? 1 : 0;
        CHECK(x.normal.dot(Eigen::Vector3f(1, 1, 1) - x.position) > 0);
        CHECK((x.color - Rgb(200, 30, 30)).norm() < 1e-3f);
    }
    CHECK(along_axes == t.size()); // cells across an edge are not flat: dropped
    TextletParams bad;
    bad.patch_size = 0;
    CHECK_THROWS_WITH(extractTextlets(pts, Eigen::Vector3f::Zero(), bad), Catch::Contains("patch_size"));
}

TEST_CASE("relations: angle, distance and normal distance of known pairs")
{
    Textlet a, b;
    a.position = {0, 0, 0};
    a.normal = {0, 0, 1};
    b.position = {0, 0, 0.1f};
    b.normal = {0, 0, -1}; // facing each other: the inside of a box
    CHECK(angleRelation(a, b) == Approx(180));
    CHECK(distanceRelation(a, b) == Approx(0.1));
    CHECK(normalDistanceRelation(a, b) == Approx(0.1)); // inward: positive
    a.normal = {0, 0, -1};
    b.normal = {0, 0, 1}; // back to back: the outside
    CHECK(normalDistanceRelation(a, b) == Approx(-0.1));
    b.normal = {1, 0, 0};
    CHECK(angleRelation(a, b) == Approx(90));
}

TEST_CASE("relations: the signature does not change with the pose, it does with the size")
{
    const Rgb red(200, 30, 30);
    const auto ref = signature(boxTextlets(0.1f, 0.08f, 0.06f, red, Eigen::Isometry3f::Identity()));
    const Eigen::Isometry3f moved = Eigen::Translation3f(0.3f, -0.2f, 0.5f) * Eigen::AngleAxisf(0.7f, Eigen::Vector3f(1, 2, 3).normalized());
    const auto same = signature(boxTextlets(0.1f, 0.08f, 0.06f, red, moved));
    const auto bigger = signature(boxTextlets(0.14f, 0.08f, 0.06f, red, moved));
    const auto blue = signature(boxTextlets(0.1f, 0.08f, 0.06f, Rgb(30, 40, 200), moved));
    REQUIRE(ref.shape.size() == 144);
    REQUIRE(ref.color.size() == 30);
    float sum = 0;
    for (float v : ref.shape)
        sum += v;
    CHECK(sum == Approx(1).margin(1e-4));
    // The cells do not follow the box (they are the camera frame's), so its textlets sample it differently.
    INFO("shape L1: moved " << l1Distance(ref.shape, same.shape) << ", 4 cm longer " << l1Distance(ref.shape, bigger.shape));
    CHECK(l1Distance(ref.shape, same.shape) < 0.5f * l1Distance(ref.shape, bigger.shape));
    CHECK(l1Distance(ref.shape, bigger.shape) > 0.2f);
    CHECK(l1Distance(ref.color, same.color) < 1e-3f);
    CHECK(l1Distance(ref.color, blue.color) > 1);
    CHECK(ref.features(Cue::Combined).size() == 174);
    CHECK_THROWS_WITH(signature({}), Catch::Contains("two textlets"));
}

TEST_CASE("relations: the separable Gaussian smoothing")
{
    std::vector<float> h(12 * 12, 0.0f);
    h[5 * 12 + 6] = 1;
    smoothHistogram(h, {12, 12}, 1.0f);
    float sum = 0;
    for (float v : h)
        sum += v;
    CHECK(sum == Approx(1).margin(1e-4)); // away from the borders nothing is lost
    CHECK(h[5 * 12 + 6] == Approx(1 / (2 * 3.14159265f)).margin(0.01f)); // the centre of a unit 2D Gaussian
    CHECK(h[5 * 12 + 7] == Approx(h[4 * 12 + 6]));                       // the same along both axes
    CHECK(h[5 * 12 + 7] / h[5 * 12 + 6] == Approx(std::exp(-0.5f)).margin(1e-3));
    std::vector<float> edge(10, 0.0f);
    edge[0] = 1;
    smoothHistogram(edge, {10}, 1.0f);
    CHECK(edge[0] > edge[1]);
    std::vector<float> keep = {0, 1, 0};
    smoothHistogram(keep, {3}, 0);
    CHECK(keep == std::vector<float>{0, 1, 0});
    CHECK_THROWS_WITH(smoothHistogram(keep, {4}, 1), Catch::Contains("3 bins"));
}
