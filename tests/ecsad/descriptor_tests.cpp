// ECSAD (section 3) on shapes with known answers: a plane, a 90 degree convex edge and the same edge
// concave, plus the bins, the interpolation and the angle map worked by hand.
#include <smx/ecsad/descriptor.h>
#include <smx/ecsad/ecsad_estimation.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace smx::ecsad;
using Catch::Detail::Approx;

namespace {

constexpr float kPi = 3.14159265358979f;

// A grid with spacing h in a square of half-size a on the plane z = 0.
std::vector<Eigen::Vector3f> plane(float h = 0.002f, float a = 0.03f)
{
    std::vector<Eigen::Vector3f> p;
    for (float x = -a; x <= a + 1e-6f; x += h)
        for (float y = -a; y <= a + 1e-6f; y += h)
            p.emplace_back(x, y, 0);
    return p;
}

// Two half-planes meeting along the x axis at `dihedral` (radians, pi = flat), opening toward +z when
// `up` (a concave groove seen from above), toward -z otherwise (a convex ridge). Grid spacing h.
std::vector<Eigen::Vector3f> edge(float dihedral, bool up, float h = 0.002f, float a = 0.03f)
{
    const float tilt = (kPi - dihedral) / 2; // each face's angle to the plane z = 0
    const float s = up ? 1.0f : -1.0f;
    std::vector<Eigen::Vector3f> p;
    for (float x = -a; x <= a + 1e-6f; x += h) {
        p.emplace_back(x, 0, 0);
        for (float u = h; u <= a + 1e-6f; u += h) {
            p.emplace_back(x, u * std::cos(tilt), s * u * std::sin(tilt));
            p.emplace_back(x, -u * std::cos(tilt), s * u * std::sin(tilt));
        }
    }
    return p;
}

const Eigen::Vector3f kOrigin = Eigen::Vector3f::Zero();
constexpr float kRadius = 0.02f; // section 4: the 20 mm support

} // namespace

TEST_CASE("ECSAD: 4 levels of 6, 12, 18, 24 bins, 30 values")
{
    const EcsadParams p;
    CHECK(azimuthBins(p, 0) == 6);
    CHECK(azimuthBins(p, 3) == 24);
    CHECK(binCount(p) == 60);
    CHECK(descriptorSize(p) == 30);
    CHECK(describe(kOrigin, plane(), kRadius).values.size() == 30);
    EcsadParams odd;
    odd.first_level_azimuth_bins = 5;
    CHECK_THROWS_WITH(checkParams(odd), Catch::Contains("first_level_azimuth_bins 5"));
    CHECK_THROWS_WITH(describe(kOrigin, {kOrigin, kOrigin}, kRadius), Catch::Contains("from 2 points"));
}

TEST_CASE("ECSAD: points fall in the bin of their radius and azimuth, the angle to the normal averaged")
{
    // Level width 20 mm / 4 = 5 mm. (3, 0, 0) mm: level 0, azimuth 0 -> bin 0, angle pi/2.
    // (0, 7, 7) mm: r = 9.9, level 1 (6 + 12 bins: offset 6), azimuth 90 deg of 12 bins of 30 deg -> bin 3,
    // global 9; angle to z: 45 deg. (0, 7, -7): the same bin, 135 deg: the bin's mean is 90 deg.
    // (-12, 0, 0): level 2 (offset 18), azimuth 180 deg of 18 bins of 20 deg -> bin 9, global 27.
    const std::vector<Eigen::Vector3f> pts = {{0.003f, 0, 0}, {0, 0.007f, 0.007f}, {0, 0.007f, -0.007f},
                                              {-0.012f, 0, 0}, {0.025f, 0, 0}, {0, 0, 0}};
    const BinAngles b = binAngles(kOrigin, pts, kRadius, LocalFrame{});
    REQUIRE(b.count.size() == 60);
    CHECK(b.count[0] == 1);
    CHECK(b.angle[0] == Approx(kPi / 2));
    CHECK(b.count[9] == 2);
    CHECK(b.angle[9] == Approx(kPi / 2));
    CHECK(b.count[27] == 1);
    int total = 0;
    for (int c : b.count)
        total += c;
    CHECK(total == 4); // the point beyond the radius and the centre itself are left out
}

TEST_CASE("ECSAD: empty bins from up to five neighbours, from the centre outwards")
{
    EcsadParams p;
    p.radial_levels = 2; // 6 + 12 bins
    BinAngles b;
    b.angle.assign(18, 0);
    b.count.assign(18, 1);
    for (size_t i = 0; i < 18; ++i)
        b.angle[i] = 0.1f * static_cast<float>(i + 1); // 0.1 .. 1.8
    // Level 0, bin 0 empty (centre 30 deg): the lower level "defined as zero", its neighbours bins 5 (0.6)
    // and 1 (0.2), the two closest of level 1 (centres 15 and 45 deg: bins 6 and 7, 0.7 and 0.8):
    // (0 + 0.6 + 0.2 + 0.7 + 0.8) / 5 = 0.46.
    // Level 1, bin 11 empty (centre 345 deg): lower bin 5 (300..360 deg) = 0.6 -- that one is measured --,
    // neighbours bin 10 (1.7) and bin 0 of level 1 (global 6, 0.7), no higher level: (0.6 + 1.7 + 0.7) / 3.
    b.count[0] = 0;
    b.count[17] = 0;
    interpolateEmptyBins(b, p);
    CHECK(b.angle[0] == Approx(0.46));
    CHECK(b.angle[17] == Approx(3.0 / 3));
    // A neighbour without points does not count: bin 1 empty too -> bin 0 from 0, 0.6, 0.7, 0.8 (and bin 1,
    // centre 90 deg, from its lower zero, bin 2 = 0.3, and the closest of level 1, centres 75 and 105 deg:
    // global bins 8 and 9, 0.9 and 1.0).
    b.angle[0] = 0.1f;
    b.count[0] = 0;
    b.count[1] = 0;
    b.count[17] = 1;
    interpolateEmptyBins(b, p);
    CHECK(b.angle[0] == Approx((0 + 0.6 + 0.7 + 0.8) / 4));
    CHECK(b.angle[1] == Approx((0 + 0.3 + 0.9 + 1.0) / 4));
}

TEST_CASE("ECSAD: on a plane every sum is near pi and the curvature near zero")
{
    const Ecsad d = describe(kOrigin, plane(), kRadius);
    for (float s : d.values)
        CHECK(s == Approx(kPi).margin(1e-3));
    CHECK(d.curvature < 1e-5f);
    CHECK(std::abs(d.frame.z.z()) == Approx(1).margin(1e-4));
    // With noise of 0.5 mm the sums stay within 0.3 rad of pi.
    std::mt19937 rng(3);
    std::normal_distribution<float> noise(0, 0.0005f);
    std::vector<Eigen::Vector3f> noisy = plane();
    for (auto& q : noisy)
        q.z() += noise(rng);
    for (float s : describe(kOrigin, noisy, kRadius).values)
        CHECK(std::abs(s - kPi) < 0.3f);
}

TEST_CASE("ECSAD: a 90 degree convex edge -- direction along the edge, sums across it near pi/2, curvature far "
          "above a plane's")
{
    const Ecsad d = describe(kOrigin, edge(kPi / 2, false), kRadius);
    CHECK(std::abs(d.frame.x.x()) > 0.99f); // the edge runs along x
    // Across the edge each face is 45 deg from the tangent plane: 45 + 45 deg = pi/2 (after the flip the
    // sums are below pi). Level 3 (24 bins of 15 deg; sums 18..29 are bins 0..11): bin 5 and 6 straddle
    // 90 deg.
    CHECK(d.values[18 + 5] == Approx(kPi / 2).margin(0.05));
    // Along the edge (bin 0: 0..15 deg, with face points near the edge) much flatter.
    CHECK(d.values[18 + 0] > kPi / 2 + 1.0f);
    const float plane_curvature = describe(kOrigin, plane(), kRadius).curvature;
    CHECK(d.curvature > 0.1f);
    CHECK(d.curvature > 1000 * std::max(plane_curvature, 1e-7f));
    // A 150 degree edge bends less: a smaller curvature, still well above the plane.
    const float shallow = describe(kOrigin, edge(5 * kPi / 6, false), kRadius).curvature;
    CHECK(shallow < d.curvature);
    CHECK(shallow > 100 * std::max(plane_curvature, 1e-7f));
}

TEST_CASE("ECSAD: the same edge point with x flipped gives the same descriptor")
{
    const auto pts = edge(kPi / 2, false);
    const Ecsad d = describe(kOrigin, pts, kRadius);
    LocalFrame flipped = d.frame;
    flipped.x = -flipped.x;
    flipped.y = -flipped.y; // y = z x x
    const std::vector<float> a = describeInFrame(kOrigin, pts, kRadius, d.frame);
    const std::vector<float> b = describeInFrame(kOrigin, pts, kRadius, flipped);
    REQUIRE(a.size() == b.size());
    for (size_t i = 0; i < a.size(); ++i)
        CHECK(a[i] == Approx(b[i]).margin(1e-5));
    // Not trivially: turned by 90 deg instead, the sums differ.
    LocalFrame turned = d.frame;
    turned.x = d.frame.y;
    turned.y = -d.frame.x;
    const std::vector<float> c = describeInFrame(kOrigin, pts, kRadius, turned);
    CHECK(std::abs(c[18] - a[18]) > 0.5f);
}

TEST_CASE("ECSAD: describe's values are the sums in its final frame")
{
    // describe counts the bins from each point's azimuth and angle once, mirrored by the flip and shifted
    // by the refinement; the same as binning again in the final frame.
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0, 0.0007f);
    for (const bool up : {false, true}) {
        auto pts = edge(2 * kPi / 3, up);
        for (auto& q : pts)
            q += Eigen::Vector3f(noise(rng), noise(rng), noise(rng));
        const Ecsad d = describe(kOrigin, pts, kRadius);
        const std::vector<float> again = describeInFrame(kOrigin, pts, kRadius, d.frame);
        for (size_t i = 0; i < again.size(); ++i)
            CHECK(d.values[i] == Approx(again[i]).margin(2e-3));
    }
}

TEST_CASE("ECSAD: concave and convex edges give the same values after the flip")
{
    const Ecsad convex = describe(kOrigin, edge(kPi / 2, false), kRadius);
    const Ecsad concave = describe(kOrigin, edge(kPi / 2, true), kRadius);
    // After the flip both normals point into the opening of the edge (the ridge opens toward -z, the
    // groove toward +z), whatever sign the scatter matrix gave.
    REQUIRE(convex.values.size() == concave.values.size());
    for (size_t i = 0; i < convex.values.size(); ++i)
        CHECK(convex.values[i] == Approx(concave.values[i]).margin(1e-4));
    CHECK(convex.curvature == Approx(concave.curvature).epsilon(1e-3));
    CHECK(convex.frame.z.z() < 0);
    CHECK(concave.frame.z.z() > 0);
    // Without the flip the sign would show: the ridge with its normal up (away from its opening) has sums
    // above pi, pi + pi/2 across it.
    const std::vector<float> raw = describeInFrame(kOrigin, edge(kPi / 2, false), kRadius, LocalFrame{});
    CHECK(raw[18 + 5] == Approx(3 * kPi / 2).margin(0.05));
}

TEST_CASE("ECSAD: the angle map of a plane is zero, of an edge elongated across it")
{
    const EcsadParams p;
    const AngleMap flat = angleMap(std::vector<float>(30, kPi), p);
    CHECK(flat.largest_eigenvalue == Approx(0).margin(1e-9));
    // Sums pi/2 only at the bins across the x axis (azimuth 90 deg): the map is elongated along y, the
    // edge direction of the smallest eigenvalue is x.
    std::vector<float> sums(30, kPi);
    sums[1] = kPi / 2;  // level 0: 3 pairs of 60 deg, centre 90 deg
    sums[3 + 2] = kPi / 2;  // level 1: 6 pairs of 30 deg, centres 15 .. 165: 75 and 105 deg
    sums[3 + 3] = kPi / 2;
    const AngleMap a = angleMap(sums, p);
    CHECK(std::abs(a.edge_direction.x()) > 0.95f);
    CHECK(a.largest_eigenvalue > 10 * a.smallest_eigenvalue);
    CHECK_THROWS_WITH(angleMap(std::vector<float>(29, kPi), p), Catch::Contains("29 sums, expected 30"));
}

TEST_CASE("ECSAD over a cloud: down-sampled, normals toward the viewpoint, edges above faces")
{
    // A box corner region: the faces z = 0 (top) and y = 0 (front) of a box below z = 0 and behind y = 0,
    // sampled at 1 mm, seen from (0, 0.5, 0.5).
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (float x = -0.05f; x <= 0.05f; x += 0.001f)
        for (float u = 0; u <= 0.05f; u += 0.001f) {
            cloud->push_back({x, u, 0});       // top face, y from 0 to 5 cm
            cloud->push_back({x, 0, -u - 0.001f}); // front face, down from the edge
        }
    cloud->push_back({NAN, 0, 0});
    EstimationParams params;
    params.viewpoint = Eigen::Vector3f(0, 0.5f, 0.5f);
    EcsadEstimation est(params);
    EcsadCloud out;
    CHECK_THROWS_WITH(est.compute(out), Catch::Contains("no input cloud"));
    est.setInputCloud(cloud);
    est.compute(out);
    REQUIRE(out.points.size() == out.descriptors.size());
    CHECK(out.points.size() < cloud->size() / 10); // 4 mm from 1 mm
    double edge_curv = 0, face_curv = 0;
    int edges = 0, faces = 0;
    for (size_t i = 0; i < out.points.size(); ++i) {
        const auto& d = out.descriptors[i];
        const auto& q = out.points[i];
        if (!d.valid || std::abs(q.x) > 0.03f) continue; // away from the cut ends
        // The normal points to the viewpoint's side.
        CHECK(d.normal.dot(params.viewpoint - q.getVector3fMap()) > 0);
        if (d.normal_flipped) CHECK(d.orientedValues()[0] == Approx(2 * kPi - d.ecsad.values[0]));
        const float from_edge = std::max(q.y, -q.z);
        if (from_edge < 0.003f) {
            edge_curv += d.ecsad.curvature;
            ++edges;
        } else if (from_edge > 0.025f && from_edge < 0.03f) {
            face_curv += d.ecsad.curvature;
            ++faces;
        }
    }
    REQUIRE(edges > 5);
    REQUIRE(faces > 5);
    CHECK(edge_curv / edges > 20 * face_curv / faces);
    EstimationParams bad;
    bad.resolution = 0;
    CHECK_THROWS_WITH(EcsadEstimation(bad), Catch::Contains("support radius 0"));
}
