#include <smx/simulator/renderer.h>

#include <catch2/catch.hpp>

#include "scene_path.h"

#include <array>
#include <cmath>
#include <cstring>
#include <set>

using namespace smx::simulator;
using smx::test::scenePath;

namespace {
// A 10 cm cube, id 5, centred at the origin on the table (top at z = 0.1).
std::vector<WorldShape> cubeOnTable()
{
    Scene s;
    WorldShape table;
    table.shape.size = s.table.size;
    table.shape.pose = s.table.pose;
    table.label = 0;
    WorldShape cube;
    cube.shape.size = {0.1, 0.1, 0.1};
    cube.shape.pose.position = {0, 0, 0.05};
    cube.shape.color = {10, 20, 30};
    cube.label = 5;
    return {table, cube};
}

Camera topDown(double height = 1.0)
{
    Camera c;
    c.pose = Camera::lookAt({0, 0, height}, {0, 0, 0});
    return c;
}

// The top-down camera without noise and shading: colours exactly as the shapes give them.
Renderer flatTopDown()
{
    NoiseOptions n;
    n.enabled = false;
    n.shading = false;
    return Renderer(topDown(), n);
}

// A yellow checker on the `i`-th shape of the cube scene.
std::vector<WorldShape> cubeOnTableWithChecker(size_t i)
{
    std::vector<WorldShape> shapes = cubeOnTable();
    shapes[i].shape.texture.type = Texture::Type::Checker;
    shapes[i].shape.texture.color = {250, 250, 0};
    return shapes;
}

size_t at(const RenderedCloud& c, int u, int v)
{
    return static_cast<size_t>(v) * c.width + u;
}
} // namespace

TEST_CASE("noise off: a box at a known pose shows at the exact depth with its label", "[renderer]")
{
    NoiseOptions n;
    n.enabled = false;
    n.shading = false;
    Renderer r(topDown(), n);
    const RenderedCloud c = r.render(cubeOnTable());
    REQUIRE(c.width == 640);
    REQUIRE(c.height == 480);
    REQUIRE(c.xyz.size() == 3 * 640 * 480);
    REQUIRE(c.rgb.size() == 3 * 640 * 480);
    REQUIRE(c.labels.size() == 640 * 480);
    // The centre pixel's ray hits the cube top at 0.9 m.
    const size_t i = at(c, 320, 240);
    CHECK(c.xyz[3 * i + 2] == Approx(0.9).margin(1e-5));
    CHECK(c.labels[i] == 5);
    CHECK(c.rgb[3 * i] == 10);
    CHECK(c.rgb[3 * i + 2] == 30);
    // The cube's top spans ±0.05 m at 0.9 m: ±29 px around the centre; outside it, the table at 1 m.
    CHECK(c.labels[at(c, 320 + 25, 240)] == 5);
    const size_t t = at(c, 320 + 60, 240);
    CHECK(c.labels[t] == 0);
    CHECK(c.xyz[3 * t + 2] == Approx(1.0).margin(1e-5));
    CHECK(c.xyz[3 * t + 0] == Approx((380 - 319.5) / 525.0).margin(1e-5));
    // Every labelled pixel lies on the cube: x, y within ±5 cm, z between 0.9 and 1.0 m.
    for (size_t k = 0; k < c.labels.size(); ++k) {
        if (c.labels[k] != 5) continue;
        const Eigen::Vector3f p(c.xyz[3 * k], c.xyz[3 * k + 1], c.xyz[3 * k + 2]);
        REQUIRE(std::abs(p.x()) <= 0.0501f);
        REQUIRE(std::abs(p.y()) <= 0.0501f);
        REQUIRE(p.z() >= 0.8999f);
    }
    // Shading: the top (normal +z) gets colour · (ambient + (1 − ambient)·l_z).
    n.shading = true;
    r.setNoise(n);
    const RenderedCloud s = r.render(cubeOnTable());
    const double f = n.ambient + (1 - n.ambient) * n.light.normalized().z();
    CHECK(s.rgb[3 * i + 2] == std::lround(30 * f));
    CHECK(std::memcmp(s.xyz.data(), c.xyz.data(), c.xyz.size() * sizeof(float)) == 0); // NaN != NaN
}

TEST_CASE("noise on: depth within the Kinect noise, spread as the model says", "[renderer]")
{
    Renderer r(topDown(), NoiseOptions{});
    const RenderedCloud c = r.render(cubeOnTable());
    const size_t i = at(c, 320, 240);
    CHECK(c.xyz[3 * i + 2] == Approx(0.9).margin(0.01));
    CHECK(c.labels[i] == 5);
    // Table pixels at 1 m: σ ≈ 1.9 mm noise plus ≈ 0.9 mm of disparity quantization.
    double sum = 0, sum2 = 0;
    int n = 0;
    for (int v = 400; v < 470; ++v)
        for (int u = 20; u < 620; ++u) {
            const size_t k = at(c, u, v);
            if (c.labels[k] != 0 || !std::isfinite(c.xyz[3 * k + 2])) continue;
            const double e = c.xyz[3 * k + 2] - 1.0;
            sum += e, sum2 += e * e, ++n;
        }
    REQUIRE(n > 10000);
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    WARN("table at 1 m: mean error " << mean * 1000 << " mm, sd " << sd * 1000 << " mm (model sigma "
                                     << Renderer::axialSigma(1.0) * 1000 << " mm)");
    CHECK(std::abs(mean) < 0.001);
    CHECK(sd > 0.0015);
    CHECK(sd < 0.0035);
    // Disparity quantization: depths take only a few distinct values.
    for (int u : {200, 300, 400}) {
        const float z0 = c.xyz[3 * at(c, u, 400) + 2];
        REQUIRE(std::isfinite(z0));
        const double k = (525 * 0.075 * 8) / z0; // disparity in 1/8 px steps: a whole number
        CHECK(std::abs(k - std::round(k)) < 1e-2);
    }
}

TEST_CASE("pixels at grazing angles are missing", "[renderer]")
{
    NoiseOptions n;
    n.enabled = false;
    // Low over the table: the ray of pixel (320, 260) meets the table top 0.49 m ahead at ~84°.
    Camera low;
    low.pose = Camera::lookAt({0, -0.3, 0.05}, {0, 0.5, 0});
    const std::vector<WorldShape> tableOnly{cubeOnTable()[0]};
    Renderer r(low, n);
    const RenderedCloud a = r.render(tableOnly);
    CHECK(std::isnan(a.xyz[3 * at(a, 320, 260) + 2]));
    n.maxIncidenceDeg = 90;
    r.setNoise(n);
    const RenderedCloud b = r.render(tableOnly);
    CHECK(std::isfinite(b.xyz[3 * at(b, 320, 260) + 2]));
    CHECK(b.xyz[3 * at(b, 320, 260) + 2] > 0.4f);

    // A face seen head-on from the same height is there.
    Camera front;
    front.pose = Camera::lookAt({0, -1.0, 0.05}, {0, 0, 0});
    n.maxIncidenceDeg = 80;
    const RenderedCloud c = Renderer(front, n).render(cubeOnTable());
    CHECK(c.labels[at(c, 320, 230)] == 5);
    CHECK(c.xyz[3 * at(c, 320, 230) + 2] == Approx(0.95).margin(0.002));
}

TEST_CASE("spheres and cylinders render at the right depth", "[renderer]")
{
    WorldShape ball;
    ball.shape.type = ShapeType::Sphere;
    ball.shape.radius = 0.05;
    ball.shape.pose.position = {0, 0, 0.05};
    ball.label = 2;
    WorldShape can;
    can.shape.type = ShapeType::Cylinder;
    can.shape.radius = 0.03;
    can.shape.height = 0.2;
    can.shape.pose.position = {0.2, 0, 0.1};
    can.label = 3;
    NoiseOptions n;
    n.enabled = false;
    Renderer r(topDown(), n);
    const RenderedCloud c = r.render({ball, can});
    CHECK(c.xyz[3 * at(c, 320, 240) + 2] == Approx(0.9).margin(1e-4)); // half a pixel off the apex
    CHECK(c.labels[at(c, 320, 240)] == 2);
    // Can top (z = 0.2) seen at u = 319.5 + 525 · 0.2 / 0.8 ≈ 451.
    const size_t k = at(c, 451, 240);
    CHECK(c.labels[k] == 3);
    CHECK(c.xyz[3 * k + 2] == Approx(0.8).margin(1e-5));
    CHECK(std::isnan(c.xyz[3 * at(c, 10, 10) + 2])); // background: NaN, label 0
    CHECK(c.labels[at(c, 10, 10)] == 0);
}

TEST_CASE("the same seed gives the identical cloud, another seed another", "[renderer]")
{
    World w(loadScene(scenePath("clutter")));
    w.settle();
    NoiseOptions n;
    n.seed = 42;
    const RenderedCloud a = Renderer({}, n).render(w), b = Renderer({}, n).render(w);
    n.seed = 43;
    const RenderedCloud c = Renderer({}, n).render(w);
    CHECK(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)) == 0);
    CHECK(a.rgb == b.rgb);
    CHECK(a.labels == b.labels);
    CHECK(std::memcmp(a.xyz.data(), c.xyz.data(), a.xyz.size() * sizeof(float)) != 0);
    // Every object of the clutter is in view, with its id.
    std::set<uint32_t> seen(a.labels.begin(), a.labels.end());
    for (const Object& o : w.scene().objects)
        CHECK(seen.count(o.id) == 1);
}

TEST_CASE("a checker texture shows both colours and moves with the object", "[renderer]")
{
    Renderer r = flatTopDown();
    std::vector<WorldShape> shapes = cubeOnTableWithChecker(1);
    shapes[1].shape.texture.period = 0.02;
    auto coloursOnCube = [&](const RenderedCloud& c) {
        std::set<std::array<uint8_t, 3>> seen;
        for (size_t i = 0; i < c.labels.size(); ++i)
            if (c.labels[i] == 5) seen.insert({c.rgb[3 * i], c.rgb[3 * i + 1], c.rgb[3 * i + 2]});
        return seen;
    };
    const RenderedCloud before = r.render(shapes);
    CHECK(coloursOnCube(before) == std::set<std::array<uint8_t, 3>>{{10, 20, 30}, {250, 250, 0}});
    // Moved by one square (2 cm) along x, the pattern moves along: the pixel 2 cm further on shows
    // what the pixel under the old place showed. Top at 0.9 m: 2 cm is 525 * 0.02 / 0.9 = 11.7 px.
    shapes[1].shape.pose.position.x() += 0.02;
    const RenderedCloud after = r.render(shapes);
    int same = 0, checked = 0;
    for (int v = 230; v <= 250; v += 5)
        for (int u = 300; u <= 320; u += 5) {
            const double x = (u - 319.5) * 0.9 / 525.0 + 0.02; // the same point of the cube, moved
            const int u2 = int(std::lround(x * 525.0 / 0.9 + 319.5));
            ++checked;
            same += std::memcmp(&before.rgb[3 * at(before, u, v)], &after.rgb[3 * at(after, u2, v)], 3) == 0;
        }
    CHECK(same >= checked - 2); // a pixel on a square's edge may fall either side
}

// Bug (fixed with the colour image, issue 5): a pixel kept the "second colour" flag of a textured shape
// hit before a nearer untextured one, so the untextured shape showed the texture's colour there.
TEST_CASE("an untextured shape in front of a textured one shows its own colour", "[renderer]")
{
    Renderer r = flatTopDown();
    const std::vector<WorldShape> shapes = cubeOnTableWithChecker(0); // the table, cast first, textured
    const RenderedCloud c = r.render(shapes);
    const RenderedImage img = r.renderImage(shapes);
    size_t onCube = 0, wrong = 0;
    for (size_t i = 0; i < c.labels.size(); ++i) {
        if (c.labels[i] != 5) continue;
        ++onCube;
        const bool own = c.rgb[3 * i] == 10 && c.rgb[3 * i + 1] == 20 && c.rgb[3 * i + 2] == 30;
        const bool ownImage = img.rgb[3 * i] == 10 && img.rgb[3 * i + 1] == 20 && img.rgb[3 * i + 2] == 30;
        wrong += own && ownImage ? 0 : 1;
    }
    CHECK(onCube > 1000);
    CHECK(wrong == 0);
}
