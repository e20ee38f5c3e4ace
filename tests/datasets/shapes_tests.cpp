// The training shapes: meshes with the sharp edges a reader can count, labels from the geometry, and
// views with the sensors' noise.
#include <smx/datasets/shapes.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace smx::datasets;

TEST_CASE("shapes: the sharp edges of boxes, blocks, cylinders and cones")
{
    std::mt19937 rng(1);
    // A box: 4 vertical, 4 top, 4 bottom edges; the diagonals of its faces are flat.
    CHECK(sharpEdges(makeShape(ShapeKind::Box, 0.1f, rng), 30).size() == 12);
    // An L: a prism of a hexagon, 6 + 6 cap edges and 6 side edges.
    CHECK(sharpEdges(makeShape(ShapeKind::LBlock, 0.1f, rng), 30).size() == 18);
    // A T: an octagon, 8 + 8 + 8.
    CHECK(sharpEdges(makeShape(ShapeKind::TBlock, 0.1f, rng), 30).size() == 24);
    // A chamfered block: a hexagon; the chamfers bend by 45 deg, above 30: sharp too; at 50 deg not.
    const Mesh ch = makeShape(ShapeKind::ChamferedBlock, 0.1f, rng);
    CHECK(sharpEdges(ch, 30).size() == 18);
    CHECK(sharpEdges(ch, 50).size() == 18 - 4);
    // A cylinder: 48 sides bending by 7.5 deg: only the two rims, 48 segments each.
    CHECK(sharpEdges(makeShape(ShapeKind::Cylinder, 0.1f, rng), 30).size() == 96);
    // A cone: the base rim only.
    CHECK(sharpEdges(makeShape(ShapeKind::Cone, 0.1f, rng), 30).size() == 48);
}

TEST_CASE("shapes: labels from the distance to the nearest sharp edge")
{
    std::mt19937 rng(2);
    const Mesh box = makeShape(ShapeKind::Box, 0.1f, rng);
    LabeledCloud c;
    float top = 0;
    for (const auto& v : box.vertices)
        top = std::max(top, v.z());
    // On the top face: the centre, 3 mm, 6 mm and 20 mm from the edge x = max.
    float xmax = -1;
    for (const auto& v : box.vertices)
        xmax = std::max(xmax, v.x());
    for (float d : {-1.0f, 0.003f, 0.006f, 0.02f})
        c.truth.emplace_back(d < 0 ? 0.0f : xmax - d, 0.0f, top);
    labelEdges(box, c);
    CHECK(c.labels == std::vector<int>{NonEdge, Edge, Ignored, NonEdge});
    const LabeledCloud s = sampleSurface(box, 0.002f, rng);
    REQUIRE(s.points.size() == s.labels.size());
    size_t edges = 0;
    for (int l : s.labels)
        edges += l == Edge ? 1 : 0;
    CHECK(edges > s.labels.size() / 20);
    CHECK(edges < s.labels.size() / 2);
}

TEST_CASE("shapes: a view sees the front of a table scene, with the sensor's noise")
{
    std::mt19937 rng(3);
    const Mesh scene = makeTableScene(rng);
    for (const Sensor sensor : {Sensor::Kinect, Sensor::Stereo}) {
        std::mt19937 r(4);
        const LabeledCloud v = viewOf(scene, sensor, r);
        REQUIRE(v.points.size() == v.truth.size());
        REQUIRE(v.labels.size() == v.truth.size());
        CHECK(v.points.size() > 50000);
        double err = 0;
        for (size_t i = 0; i < v.truth.size(); ++i)
            err += (v.points[i].getVector3fMap() - v.truth[i]).norm();
        err /= static_cast<double>(v.truth.size());
        INFO(sensorName(sensor) << ": mean error " << err * 1000 << " mm");
        CHECK(err > 0.0002);
        CHECK(err < 0.004);
        // Seen from above the front: nothing below the table top is visible except its front side.
        size_t below = 0;
        for (const auto& t : v.truth)
            below += t.z() < -0.0301f ? 1 : 0;
        CHECK(below == 0);
    }
}

TEST_CASE("shapes: an assembly, scanned from around, has no inner faces and no symmetry")
{
    std::mt19937 rng(5);
    const Mesh m = makeShape(ShapeKind::Assembly, 0.1f, rng);
    // The block is the first prism: vertices 0-3 its bottom rectangle, 4-7 its top.
    Eigen::Vector3f lo = m.vertices[0], hi = m.vertices[0];
    for (size_t i = 0; i < 8; ++i)
        lo = lo.cwiseMin(m.vertices[i]), hi = hi.cwiseMax(m.vertices[i]);
    const auto inside = [&](const pcl::PointCloud<pcl::PointXYZ>& c) {
        size_t n = 0;
        for (const auto& p : c.points)
            n += ((p.getVector3fMap() - lo).minCoeff() > 0.002f && (hi - p.getVector3fMap()).minCoeff() > 0.002f) ? 1 : 0;
        return n;
    };
    std::mt19937 r(6);
    const size_t sampled_inside = inside(sampleSurface(m, 0.0015f, r).points); // the cone's part within the block
    const LabeledCloud scan = scanAround(m, r);
    INFO("surface samples inside the block " << sampled_inside << ", scanned " << scan.points.size());
    CHECK(sampled_inside > 20);
    CHECK(scan.points.size() > 3000);
    CHECK(inside(scan.points) == 0);
    // Seen from below too: points on the bottom face.
    size_t bottom = 0;
    for (const auto& p : scan.points)
        bottom += std::abs(p.z) < 0.001f ? 1 : 0;
    CHECK(bottom > 100);
    std::mt19937 rs(7);
    const PoseScene ps = makePoseScene(ShapeKind::Assembly, 1, Sensor::Kinect, rs);
    CHECK(ps.symmetries.size() == 1);
    CHECK(ps.occlusion > 0.3f);
    CHECK(ps.occlusion < 0.9f);
}
