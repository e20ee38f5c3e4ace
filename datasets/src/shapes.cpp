#include <smx/datasets/shapes.h>

#include <smx/perception/point_search.h>


#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

namespace smx::datasets {

using perception::PointSearch;

namespace {

constexpr float kPi = 3.14159265358979f;

using Polygon = std::vector<Eigen::Vector2f>; // counter-clockwise

float cross2(const Eigen::Vector2f& a, const Eigen::Vector2f& b)
{
    return a.x() * b.y() - a.y() * b.x();
}

// Ear clipping of a simple counter-clockwise polygon: triangles as index triples.
std::vector<Eigen::Vector3i> triangulate(const Polygon& poly)
{
    std::vector<int> idx(poly.size());
    for (size_t i = 0; i < idx.size(); ++i)
        idx[i] = static_cast<int>(i);
    std::vector<Eigen::Vector3i> out;
    while (idx.size() > 3) {
        bool clipped = false;
        for (size_t i = 0; i < idx.size() && !clipped; ++i) {
            const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i], c = idx[(i + 1) % idx.size()];
            const Eigen::Vector2f &pa = poly[static_cast<size_t>(a)], &pb = poly[static_cast<size_t>(b)],
                                  &pc = poly[static_cast<size_t>(c)];
            if (cross2(pb - pa, pc - pb) <= 0) continue; // reflex corner
            bool inside = false;
            for (int j : idx) {
                if (j == a || j == b || j == c) continue;
                const Eigen::Vector2f& p = poly[static_cast<size_t>(j)];
                if (cross2(pb - pa, p - pa) > 0 && cross2(pc - pb, p - pb) > 0 && cross2(pa - pc, p - pc) > 0)
                    inside = true;
            }
            if (inside) continue;
            out.emplace_back(a, b, c);
            idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
            clipped = true;
        }
        if (!clipped) throw std::logic_error("polygon cannot be triangulated (not simple or not counter-clockwise)");
    }
    out.emplace_back(idx[0], idx[1], idx[2]);
    return out;
}

// A prism: the polygon at z = 0 and z = h, shared vertices along every edge.
Mesh extrude(const Polygon& poly, float h)
{
    Mesh m;
    const int n = static_cast<int>(poly.size());
    for (const auto& p : poly)
        m.vertices.emplace_back(p.x(), p.y(), 0);
    for (const auto& p : poly)
        m.vertices.emplace_back(p.x(), p.y(), h);
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        m.triangles.emplace_back(i, j, n + j); // outward for a counter-clockwise polygon
        m.triangles.emplace_back(i, n + j, n + i);
    }
    for (const auto& t : triangulate(poly)) {
        m.triangles.emplace_back(n + t.x(), n + t.y(), n + t.z()); // top, facing +z
        m.triangles.emplace_back(t.x(), t.z(), t.y());             // bottom, facing -z
    }
    return m;
}

Polygon rectangle(float sx, float sy)
{
    return {{-sx / 2, -sy / 2}, {sx / 2, -sy / 2}, {sx / 2, sy / 2}, {-sx / 2, sy / 2}};
}

Polygon regular(int sides, float r)
{
    Polygon p;
    for (int i = 0; i < sides; ++i)
        p.emplace_back(r * std::cos(2 * kPi * i / sides), r * std::sin(2 * kPi * i / sides));
    return p;
}

// Rotates a mesh so that its y axis points up (a prism extruded along z lies on its side) and puts it
// on z = 0.
Mesh layDown(Mesh m)
{
    float zmin = std::numeric_limits<float>::max();
    for (auto& v : m.vertices) {
        v = Eigen::Vector3f(v.x(), v.z(), v.y()); // swap y and z: a mirror, so flip the triangles
        zmin = std::min(zmin, v.z());
    }
    for (auto& v : m.vertices)
        v.z() -= zmin;
    for (auto& t : m.triangles)
        std::swap(t.y(), t.z());
    // Centre along the new y (the old extrusion axis).
    float ymin = std::numeric_limits<float>::max(), ymax = -ymin;
    for (const auto& v : m.vertices) {
        ymin = std::min(ymin, v.y());
        ymax = std::max(ymax, v.y());
    }
    for (auto& v : m.vertices)
        v.y() -= (ymin + ymax) / 2;
    return m;
}

// A cone of 48 sides on z = 0, its apex at height h.
Mesh cone(float radius, float h)
{
    Mesh m;
    for (const auto& p : regular(48, radius))
        m.vertices.emplace_back(p.x(), p.y(), 0);
    m.vertices.emplace_back(0, 0, h); // apex: 48
    m.vertices.emplace_back(0, 0, 0); // base centre: 49
    for (int i = 0; i < 48; ++i) {
        const int j = (i + 1) % 48;
        m.triangles.emplace_back(i, j, 48);
        m.triangles.emplace_back(j, i, 49);
    }
    return m;
}

float uniform(std::mt19937& rng, float a, float b)
{
    return std::uniform_real_distribution<float>(a, b)(rng);
}

float pointSegmentDistance(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b)
{
    const Eigen::Vector3f ab = b - a;
    const float l2 = ab.squaredNorm();
    const float t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0f, 1.0f) : 0.0f;
    return (a + t * ab - p).norm();
}

} // namespace

void Mesh::append(const Mesh& other, const Eigen::Isometry3f& pose)
{
    const int base = static_cast<int>(vertices.size());
    for (const auto& v : other.vertices)
        vertices.push_back(pose * v);
    for (const auto& t : other.triangles)
        triangles.emplace_back(base + t.x(), base + t.y(), base + t.z());
}

const char* shapeName(ShapeKind k)
{
    switch (k) {
    case ShapeKind::Box: return "box";
    case ShapeKind::LBlock: return "L block";
    case ShapeKind::TBlock: return "T block";
    case ShapeKind::ChamferedBlock: return "chamfered block";
    case ShapeKind::Cylinder: return "cylinder";
    case ShapeKind::Cone: return "cone";
    case ShapeKind::Assembly: return "assembly";
    }
    return "?";
}

std::vector<ShapeKind> allShapes()
{
    return {ShapeKind::Box,           ShapeKind::LBlock,   ShapeKind::TBlock,
            ShapeKind::ChamferedBlock, ShapeKind::Cylinder, ShapeKind::Cone};
}

Mesh makeShape(ShapeKind kind, float size, std::mt19937& rng)
{
    const float a = size * uniform(rng, 0.7f, 1.0f), b = size * uniform(rng, 0.5f, 1.0f);
    const float h = size * uniform(rng, 0.5f, 1.0f);
    switch (kind) {
    case ShapeKind::Box: return extrude(rectangle(a, b), h);
    case ShapeKind::LBlock: {
        const float t = a * uniform(rng, 0.3f, 0.45f); // arm thickness; the L lies in x-z, extruded in y
        const Polygon l = {{0, 0}, {a, 0}, {a, t}, {t, t}, {t, h}, {0, h}};
        Polygon centred;
        for (const auto& p : l)
            centred.emplace_back(p.x() - a / 2, p.y());
        return layDown(extrude(centred, b));
    }
    case ShapeKind::TBlock: {
        const float t = a * uniform(rng, 0.25f, 0.35f), s = h * uniform(rng, 0.3f, 0.45f);
        const Polygon tp = {{-t / 2, 0}, {t / 2, 0}, {t / 2, h - s}, {a / 2, h - s}, {a / 2, h},
                            {-a / 2, h}, {-a / 2, h - s}, {-t / 2, h - s}};
        return layDown(extrude(tp, b));
    }
    case ShapeKind::ChamferedBlock: {
        const float c = std::min(a, h) * uniform(rng, 0.15f, 0.3f); // the top edges cut at 45 deg
        const Polygon ch = {{-a / 2, 0}, {a / 2, 0}, {a / 2, h - c}, {a / 2 - c, h}, {-a / 2 + c, h}, {-a / 2, h - c}};
        return layDown(extrude(ch, b));
    }
    case ShapeKind::Cylinder: return extrude(regular(48, a / 2), h);
    case ShapeKind::Cone: return cone(a / 2, h);
    case ShapeKind::Assembly: {
        // A block (a x b, 0.6 h high), a cylinder standing off centre on its top, a cone against one side.
        Mesh m = extrude(rectangle(a, b), 0.6f * h);
        const float r = std::min(a, b) * uniform(rng, 0.15f, 0.22f);
        const float cx = (a / 2 - r) * uniform(rng, 0.4f, 0.9f), cy = (b / 2 - r) * uniform(rng, -0.9f, 0.9f);
        m.append(extrude(regular(48, r), size * uniform(rng, 0.3f, 0.5f)),
                 Eigen::Isometry3f(Eigen::Translation3f(cx, cy, 0.6f * h)));
        const float rc = b * uniform(rng, 0.2f, 0.3f);
        m.append(cone(rc, h * uniform(rng, 0.5f, 0.8f)),
                 Eigen::Isometry3f(Eigen::Translation3f(-a / 2 - 0.4f * rc, b * uniform(rng, -0.2f, 0.2f), 0)));
        return m;
    }
    }
    throw std::invalid_argument("unknown shape kind");
}

Mesh makeBox(float x, float y, float z)
{
    return extrude(rectangle(x, y), z);
}

Mesh makeTable(float width, float depth, float thickness)
{
    Mesh table;
    table.append(extrude(rectangle(width, depth), thickness), Eigen::Isometry3f(Eigen::Translation3f(0, 0, -thickness)));
    return table;
}

Mesh makeTableScene(std::mt19937& rng)
{
    Mesh scene = makeTable();
    std::vector<std::pair<Eigen::Vector2f, float>> placed; // centre, radius
    const int objects = std::uniform_int_distribution<int>(2, 4)(rng);
    const auto kinds = allShapes();
    for (int k = 0, tries = 0; k < objects && tries < 200; ++tries) {
        const float size = uniform(rng, 0.06f, 0.12f);
        const Eigen::Vector2f c(uniform(rng, -0.22f, 0.22f), uniform(rng, -0.12f, 0.12f));
        const float r = size * 0.8f;
        bool free = true;
        for (const auto& [pc, pr] : placed)
            free = free && (pc - c).norm() > pr + r + 0.01f;
        if (!free) continue;
        placed.emplace_back(c, r);
        const ShapeKind kind = kinds[std::uniform_int_distribution<size_t>(0, kinds.size() - 1)(rng)];
        const Mesh shape = makeShape(kind, size, rng);
        const Eigen::Isometry3f pose =
            Eigen::Translation3f(c.x(), c.y(), 0) * Eigen::AngleAxisf(uniform(rng, 0, 2 * kPi), Eigen::Vector3f::UnitZ());
        scene.append(shape, pose);
        ++k;
    }
    return scene;
}

std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> sharpEdges(const Mesh& m, float sharp_angle_deg)
{
    std::map<std::pair<int, int>, std::vector<size_t>> faces_of_edge;
    std::vector<Eigen::Vector3f> normal(m.triangles.size());
    for (size_t f = 0; f < m.triangles.size(); ++f) {
        const auto& t = m.triangles[f];
        const Eigen::Vector3f &a = m.vertices[static_cast<size_t>(t.x())], &b = m.vertices[static_cast<size_t>(t.y())],
                              &c = m.vertices[static_cast<size_t>(t.z())];
        normal[f] = (b - a).cross(c - a).normalized();
        for (int e = 0; e < 3; ++e) {
            const int u = t[e], v = t[(e + 1) % 3];
            faces_of_edge[{std::min(u, v), std::max(u, v)}].push_back(f);
        }
    }
    const float cos_sharp = std::cos(sharp_angle_deg * kPi / 180);
    std::vector<std::pair<Eigen::Vector3f, Eigen::Vector3f>> out;
    for (const auto& [e, faces] : faces_of_edge)
        // Two faces bending by more than the sharp angle (a boundary edge of one face is no geometric edge).
        if (faces.size() == 2 && normal[faces[0]].dot(normal[faces[1]]) < cos_sharp)
            out.emplace_back(m.vertices[static_cast<size_t>(e.first)], m.vertices[static_cast<size_t>(e.second)]);
    return out;
}

void labelEdges(const Mesh& mesh, LabeledCloud& cloud, const LabelParams& params)
{
    const auto edges = sharpEdges(mesh, params.sharp_angle_deg);
    cloud.labels.assign(cloud.truth.size(), NonEdge);
    for (size_t i = 0; i < cloud.truth.size(); ++i) {
        float d = std::numeric_limits<float>::max();
        for (const auto& [a, b] : edges)
            d = std::min(d, pointSegmentDistance(cloud.truth[i], a, b));
        cloud.labels[i] = d <= params.edge_width ? Edge : d <= params.ignore_width ? Ignored : NonEdge;
    }
}

LabeledCloud sampleSurface(const Mesh& mesh, float spacing, std::mt19937& rng, const LabelParams& labels)
{
    if (!(spacing > 0)) throw std::invalid_argument("surface sampling spacing must be positive");
    LabeledCloud out;
    std::uniform_real_distribution<float> u(0, 1);
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f &a = mesh.vertices[static_cast<size_t>(t.x())], &b = mesh.vertices[static_cast<size_t>(t.y())],
                              &c = mesh.vertices[static_cast<size_t>(t.z())];
        const float area = 0.5f * (b - a).cross(c - a).norm();
        const float expected = area / (spacing * spacing);
        int n = static_cast<int>(expected);
        if (u(rng) < expected - static_cast<float>(n)) ++n;
        for (int k = 0; k < n; ++k) {
            float r1 = u(rng), r2 = u(rng);
            if (r1 + r2 > 1) {
                r1 = 1 - r1;
                r2 = 1 - r2;
            }
            const Eigen::Vector3f p = a + r1 * (b - a) + r2 * (c - a);
            out.truth.push_back(p);
            out.points.push_back({p.x(), p.y(), p.z()});
        }
    }
    labelEdges(mesh, out, labels);
    return out;
}

const char* sensorName(Sensor s)
{
    return s == Sensor::Stereo ? "stereo" : s == Sensor::Kinect ? "kinect" : "laser";
}

LabeledCloud viewOf(const Mesh& mesh, Sensor sensor, std::mt19937& rng, const ViewParams& view, const LabelParams& labels)
{
    const Eigen::Vector3f f = (view.target - view.camera).normalized();
    const Eigen::Vector3f r = f.cross(Eigen::Vector3f::UnitZ()).normalized();
    const Eigen::Vector3f d = f.cross(r); // image down
    const float cx = (view.width - 1) / 2.0f, cy = (view.height - 1) / 2.0f;
    const auto ray = [&](int u, int v) { return Eigen::Vector3f(f + (u - cx) / view.focal * r + (v - cy) / view.focal * d); };
    const size_t n = static_cast<size_t>(view.width) * static_cast<size_t>(view.height);
    std::vector<float> depth(n, std::numeric_limits<float>::infinity()); // along f (ray . f = 1)
    // Rasterized ray casting: each triangle tests the pixels of its projected bounding box.
    for (const auto& t : mesh.triangles) {
        const Eigen::Vector3f &a = mesh.vertices[static_cast<size_t>(t.x())], &b = mesh.vertices[static_cast<size_t>(t.y())],
                              &c = mesh.vertices[static_cast<size_t>(t.z())];
        float umin = 1e9f, umax = -1e9f, vmin = 1e9f, vmax = -1e9f;
        bool behind = false;
        for (const Eigen::Vector3f* p : {&a, &b, &c}) {
            const Eigen::Vector3f q = *p - view.camera;
            const float z = q.dot(f);
            if (z < 0.05f) behind = true;
            const float pu = cx + view.focal * q.dot(r) / z, pv = cy + view.focal * q.dot(d) / z;
            umin = std::min(umin, pu);
            umax = std::max(umax, pu);
            vmin = std::min(vmin, pv);
            vmax = std::max(vmax, pv);
        }
        if (behind) continue;
        const int u0 = std::max(0, static_cast<int>(std::floor(umin))), u1 = std::min(view.width - 1, static_cast<int>(std::ceil(umax)));
        const int v0 = std::max(0, static_cast<int>(std::floor(vmin))), v1 = std::min(view.height - 1, static_cast<int>(std::ceil(vmax)));
        const Eigen::Vector3f e1 = b - a, e2 = c - a;
        for (int v = v0; v <= v1; ++v)
            for (int u = u0; u <= u1; ++u) {
                const Eigen::Vector3f dir = ray(u, v);
                // Moller-Trumbore.
                const Eigen::Vector3f p = dir.cross(e2);
                const float det = e1.dot(p);
                if (std::abs(det) < 1e-12f) continue;
                const Eigen::Vector3f s = view.camera - a;
                const float bu = s.dot(p) / det;
                if (bu < 0 || bu > 1) continue;
                const Eigen::Vector3f q = s.cross(e1);
                const float bv = dir.dot(q) / det;
                if (bv < 0 || bu + bv > 1) continue;
                const float tz = e2.dot(q) / det;
                float& z = depth[static_cast<size_t>(v) * static_cast<size_t>(view.width) + static_cast<size_t>(u)];
                if (tz > 0.05f && tz < z) z = tz;
            }
    }
    std::vector<float> measured = depth;
    std::normal_distribution<float> gauss(0, 1);
    std::uniform_real_distribution<float> unit(0, 1);
    const auto at = [&](int u, int v) { return depth[static_cast<size_t>(v) * static_cast<size_t>(view.width) + static_cast<size_t>(u)]; };
    for (int v = 0; v < view.height; ++v)
        for (int u = 0; u < view.width; ++u) {
            const size_t i = static_cast<size_t>(v) * static_cast<size_t>(view.width) + static_cast<size_t>(u);
            const float z = depth[i];
            if (!std::isfinite(z)) continue;
            if (sensor == Sensor::Laser) {
                measured[i] = z + 0.0002f * gauss(rng); // a laser scanner's 0.2 mm
            } else if (sensor == Sensor::Kinect) {
                const float sigma = 0.0012f + 0.0019f * (z - 0.4f) * (z - 0.4f); // Nguyen et al. 2012, axial
                const float step = z * z / (view.focal * 0.075f) / 8;          // 1/8 px disparity, 7.5 cm baseline
                measured[i] = std::round((z + sigma * gauss(rng)) / step) * step;
            } else {
                // Block matching: the 5 x 5 window's mean over the same surface (within 1 cm in depth).
                double sum = 0;
                int k = 0;
                bool discontinuity = false;
                for (int dv = -2; dv <= 2; ++dv)
                    for (int du = -2; du <= 2; ++du) {
                        const int uu = u + du, vv = v + dv;
                        if (uu < 0 || vv < 0 || uu >= view.width || vv >= view.height) continue;
                        const float zz = at(uu, vv);
                        if (std::isfinite(zz) && std::abs(zz - z) < 0.01f) {
                            sum += zz;
                            ++k;
                        } else {
                            discontinuity = true;
                        }
                    }
                measured[i] = discontinuity && unit(rng) < 0.3f ? std::numeric_limits<float>::infinity()
                                                               : static_cast<float>(sum / k) + 0.0005f * gauss(rng);
            }
        }
    LabeledCloud out;
    for (int v = 0; v < view.height; ++v)
        for (int u = 0; u < view.width; ++u) {
            const size_t i = static_cast<size_t>(v) * static_cast<size_t>(view.width) + static_cast<size_t>(u);
            if (!std::isfinite(depth[i]) || !std::isfinite(measured[i])) continue;
            const Eigen::Vector3f dir = ray(u, v);
            out.truth.push_back(view.camera + depth[i] * dir);
            const Eigen::Vector3f p = view.camera + measured[i] * dir;
            out.points.push_back({p.x(), p.y(), p.z()});
        }
    labelEdges(mesh, out, labels);
    return out;
}

LabeledCloud scanAround(const Mesh& shape, std::mt19937& rng)
{
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9f), hi = -lo;
    for (const auto& v : shape.vertices)
        lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    ViewParams vp;
    vp.target = (lo + hi) / 2;
    std::map<std::tuple<int, int, int>, pcl::PointXYZ> voxels;
    for (int k = 0; k < 12; ++k) {
        const float azimuth = 2 * kPi * static_cast<float>(k % 8) / 8 + (k >= 8 ? kPi / 8 : 0);
        const float elevation = (k < 8 ? 35.0f : -30.0f) * kPi / 180;
        vp.camera = vp.target + 0.45f * Eigen::Vector3f(std::cos(elevation) * std::cos(azimuth),
                                                        std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
        for (const auto& p : viewOf(shape, Sensor::Laser, rng, vp).points) {
            const auto key = std::make_tuple(static_cast<int>(std::floor(p.x / 0.0015f)), static_cast<int>(std::floor(p.y / 0.0015f)),
                                             static_cast<int>(std::floor(p.z / 0.0015f)));
            voxels.emplace(key, p);
        }
    }
    LabeledCloud out;
    for (const auto& [key, p] : voxels)
        out.points.push_back(p);
    return out;
}

PoseScene makePoseScene(ShapeKind kind, int occluders, Sensor sensor, std::mt19937& rng, const ViewParams& view)
{
    if (occluders < 0) throw std::invalid_argument("a pose scene needs 0 or more occluders, not " + std::to_string(occluders));
    PoseScene ps;
    ps.kind = kind;
    ps.camera = view.camera;
    const float size = uniform(rng, 0.07f, 0.11f);
    const Mesh shape = makeShape(kind, size, rng);
    const LabeledCloud surface = kind == ShapeKind::Assembly ? scanAround(shape, rng) : sampleSurface(shape, 0.0015f, rng);
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const auto& p : surface.points)
        centroid += p.getVector3fMap();
    centroid /= static_cast<float>(std::max<size_t>(1, surface.points.size()));
    for (const auto& p : surface.points)
        ps.model.push_back({p.x - centroid.x(), p.y - centroid.y(), p.z - centroid.z()});
    // Symmetries: of the 24 rotations that map the model axes onto each other (half and quarter turns about
    // them, half turns about the diagonals of their planes, thirds of turns about the space diagonals), those
    // that put (nearly) every model point onto the model again -- a box with two equal sides has quarter
    // turns, an L block with equal arms a diagonal half turn.
    ps.symmetries.push_back(Eigen::Matrix4f::Identity());
    const PointSearch model_tree(ps.model);
    std::vector<int> nn(1);
    std::vector<float> d2(1);
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (const auto& perm : perms)
        for (int signs = 0; signs < 8; ++signs) {
            Eigen::Matrix3f R = Eigen::Matrix3f::Zero();
            for (int row = 0; row < 3; ++row)
                R(row, perm[row]) = (signs >> row) & 1 ? -1.0f : 1.0f;
            if (R.determinant() < 0 || R.isIdentity()) continue; // mirrors, and the identity already in
            size_t off = 0;
            for (const auto& p : ps.model.points) {
                const Eigen::Vector3f q = R * p.getVector3fMap();
                model_tree.nearest(q, 1, nn, d2);
                if (d2.empty() || d2[0] > 0.003f * 0.003f) ++off;
            }
            if (off < ps.model.size() / 50) {
                Eigen::Matrix4f S = Eigen::Matrix4f::Identity();
                S.topLeftCorner<3, 3>() = R;
                ps.symmetries.push_back(S);
            }
        }
    // The object somewhere near the middle of the table, turned about z; occluders 8-16 cm closer to the
    // camera (at y = -0.55), a shape beside it.
    const Eigen::Vector2f at(uniform(rng, -0.08f, 0.08f), uniform(rng, 0.0f, 0.08f));
    const Eigen::Isometry3f placement =
        Eigen::Translation3f(at.x(), at.y(), 0) * Eigen::AngleAxisf(uniform(rng, 0, 2 * kPi), Eigen::Vector3f::UnitZ());
    ps.truth = (placement * Eigen::Translation3f(centroid)).matrix();
    Mesh scene = makeTable();
    scene.append(shape, placement);
    std::vector<std::pair<Eigen::Vector2f, float>> placed = {{at, size * 0.75f}};
    const auto kinds = allShapes();
    const auto place = [&](const Eigen::Vector2f& c, float s) {
        for (const auto& [pc, pr] : placed)
            if ((pc - c).norm() < pr + 0.75f * s + 0.01f) return false;
        placed.emplace_back(c, 0.75f * s);
        const Mesh m = makeShape(kinds[std::uniform_int_distribution<size_t>(0, kinds.size() - 1)(rng)], s, rng);
        scene.append(m, Eigen::Isometry3f(Eigen::Translation3f(c.x(), c.y(), 0) *
                                          Eigen::AngleAxisf(uniform(rng, 0, 2 * kPi), Eigen::Vector3f::UnitZ())));
        return true;
    };
    for (int k = 0, tries = 0; k < occluders && tries < 100; ++tries) {
        const float s = uniform(rng, 0.05f, 0.10f);
        k += place({at.x() + uniform(rng, -0.08f, 0.08f), at.y() - uniform(rng, 0.08f, 0.16f)}, s) ? 1 : 0;
    }
    for (int tries = 0; tries < 20; ++tries) {
        const float side = uniform(rng, 0, 1) < 0.5f ? -1.0f : 1.0f;
        if (place({at.x() + side * uniform(rng, 0.14f, 0.2f), at.y() + uniform(rng, -0.05f, 0.05f)}, uniform(rng, 0.05f, 0.1f)))
            break;
    }
    ps.view = viewOf(scene, sensor, rng, view);
    // Occlusion: the model points (on the table, above its top) that a true view point lies next to are seen.
    pcl::PointCloud<pcl::PointXYZ> truth;
    for (const auto& t : ps.view.truth)
        truth.push_back({t.x(), t.y(), t.z()});
    const PointSearch view_tree(truth);
    size_t seen = 0;
    const Eigen::Matrix3f R = ps.truth.topLeftCorner<3, 3>();
    const Eigen::Vector3f t = ps.truth.topRightCorner<3, 1>();
    for (const auto& p : ps.model.points) {
        const Eigen::Vector3f q = R * p.getVector3fMap() + t;
        if (q.z() < 0.001f) continue; // the bottom face, on the table
        view_tree.nearest(q, 1, nn, d2);
        if (!d2.empty() && d2[0] < 0.0015f * 0.0015f) ++seen;
    }
    ps.occlusion = 1 - static_cast<float>(seen) / static_cast<float>(std::max<size_t>(1, ps.model.size()));
    return ps;
}

PoseSeriesEntry poseSeriesEntry(int i)
{
    static const ShapeKind blocks[] = {ShapeKind::LBlock, ShapeKind::TBlock, ShapeKind::ChamferedBlock, ShapeKind::Box};
    const int n = std::max(0, i);
    return {n % 2 == 0 ? ShapeKind::Assembly : blocks[(n / 2) % 4], (n / 2) % 4};
}

CutObject cutObject(const pcl::PointCloud<pcl::PointXYZ>& scene, const pcl::PointCloud<pcl::PointXYZ>& object)
{
    if (scene.height < 2 || scene.size() != static_cast<size_t>(scene.width) * scene.height)
        throw std::invalid_argument("cutObject: the scene is not organized (" + std::to_string(scene.width) + " x " +
                                    std::to_string(scene.height) + ")");
    CutObject c;
    c.scene = scene;
    pcl::PointCloud<pcl::PointXYZ> finite;
    std::vector<size_t> pixel_of;
    for (size_t i = 0; i < scene.size(); ++i)
        if (std::isfinite(scene[i].z)) finite.push_back(scene[i]), pixel_of.push_back(i);
    if (finite.empty()) throw std::invalid_argument("cutObject: the scene has no finite point");
    const PointSearch tree(finite);
    std::vector<int> nn(1);
    std::vector<float> d2(1);
    c.u0 = static_cast<int>(scene.width), c.v0 = static_cast<int>(scene.height);
    c.z_front = std::numeric_limits<float>::max();
    for (const auto& p : object.points) {
        if (!std::isfinite(p.z)) continue;
        c.centroid += p.getVector3fMap();
        tree.nearest(p.getVector3fMap(), 1, nn, d2);
        if (d2.empty() || d2[0] > 1e-8f) continue; // the very scene point
        const size_t px = pixel_of[static_cast<size_t>(nn[0])];
        c.pixels.push_back(px);
        const int u = static_cast<int>(px % scene.width), v = static_cast<int>(px / scene.width);
        c.u0 = std::min(c.u0, u), c.u1 = std::max(c.u1, u), c.v0 = std::min(c.v0, v), c.v1 = std::max(c.v1, v);
        c.z_front = std::min(c.z_front, p.z);
        c.model.push_back(p);
    }
    if (c.pixels.size() < 3)
        throw std::invalid_argument("cutObject: " + std::to_string(c.pixels.size()) + " of the object's points are in the scene");
    c.centroid = Eigen::Vector3f::Zero();
    for (const auto& p : c.model.points)
        c.centroid += p.getVector3fMap();
    c.centroid /= static_cast<float>(c.model.size());
    for (auto& p : c.model.points)
        p.getVector3fMap() -= c.centroid;
    return c;
}

OccludedView occludedView(const CutObject& c, int k, int n, std::mt19937& rng)
{
    OccludedView o;
    std::uniform_real_distribution<float> u(0, 1);
    o.side = k % 4;
    o.share = 0.9f * static_cast<float>(k) / static_cast<float>(std::max(1, n - 1));
    int a0 = c.u0 - 30, a1 = c.u1 + 30, b0 = c.v0 - 30, b1 = c.v1 + 30;
    if (o.side == 0) a1 = c.u0 + static_cast<int>(o.share * static_cast<float>(c.u1 - c.u0));
    if (o.side == 1) a0 = c.u1 - static_cast<int>(o.share * static_cast<float>(c.u1 - c.u0));
    if (o.side == 2) b1 = c.v0 + static_cast<int>(o.share * static_cast<float>(c.v1 - c.v0));
    if (o.side == 3) b0 = c.v1 - static_cast<int>(o.share * static_cast<float>(c.v1 - c.v0));
    o.occluder_depth = c.z_front - (0.05f + 0.1f * u(rng));
    std::normal_distribution<float> noise(0, 0.0015f);
    std::vector<bool> hidden(c.scene.size(), false);
    const int width = static_cast<int>(c.scene.width);
    for (size_t i = 0; i < c.scene.size(); ++i) {
        pcl::PointXYZ p = c.scene[i];
        if (!std::isfinite(p.z)) continue;
        const int pu = static_cast<int>(i) % width, pv = static_cast<int>(i) / width;
        if (o.share > 0 && pu >= a0 && pu <= a1 && pv >= b0 && pv <= b1 && p.z > o.occluder_depth) {
            const float z = o.occluder_depth + noise(rng); // the same ray, ending on the occluder
            p.x *= z / p.z, p.y *= z / p.z, p.z = z;
            hidden[i] = true;
        }
        o.scene.push_back(p);
    }
    size_t gone = 0;
    for (size_t px : c.pixels)
        gone += hidden[px] ? 1 : 0;
    o.occlusion = static_cast<float>(gone) / static_cast<float>(c.pixels.size());
    // The model in a random frame m; the truth puts it back: centroid * m^-1.
    const Eigen::Vector3f axis = Eigen::Vector3f(u(rng) - 0.5f, u(rng) - 0.5f, u(rng) - 0.5f).normalized();
    const Eigen::Isometry3f m = Eigen::Translation3f(0.2f * (u(rng) - 0.5f), 0.2f * (u(rng) - 0.5f), 0.2f * (u(rng) - 0.5f)) *
                                Eigen::AngleAxisf(kPi * u(rng), axis);
    for (const auto& p : c.model.points) {
        const Eigen::Vector3f q = m * p.getVector3fMap();
        o.model.push_back({q.x(), q.y(), q.z()});
    }
    o.truth = (Eigen::Translation3f(c.centroid) * m.inverse()).matrix();
    return o;
}

} // namespace smx::datasets
