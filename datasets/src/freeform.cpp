#include <smx/datasets/freeform.h>

#include <smx/perception/point_search.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace smx::datasets {

using perception::PointSearch;

namespace {

constexpr float kPi = 3.14159265358979f;

float uniformIn(std::mt19937& rng, float a, float b)
{
    return std::uniform_real_distribution<float>(a, b)(rng);
}

// Surface samples without edge labels (no face bends by more than 180 deg: no sharp edge to label by).
pcl::PointCloud<pcl::PointXYZ> surfacePoints(const Mesh& mesh, float spacing, std::mt19937& rng)
{
    LabelParams none;
    none.sharp_angle_deg = 180;
    return sampleSurface(mesh, spacing, rng, none).points;
}

// The next line of an OFF file that is neither empty nor a comment.
bool contentLine(std::istream& in, std::string& line)
{
    while (std::getline(in, line)) {
        const size_t hash = line.find('#');
        if (hash != std::string::npos) line.resize(hash);
        if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
}

Eigen::Matrix4f homogeneous(const Eigen::Matrix3f& R, const Eigen::Vector3f& t = Eigen::Vector3f::Zero())
{
    Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
    T.topLeftCorner<3, 3>() = R;
    T.topRightCorner<3, 1>() = t;
    return T;
}

// A rotation uniformly distributed over SO(3) (a normalized 4-D Gaussian as quaternion).
Eigen::Matrix3f randomRotation(std::mt19937& rng)
{
    std::normal_distribution<float> g(0, 1);
    Eigen::Quaternionf q(g(rng), g(rng), g(rng), g(rng));
    q.normalize();
    return q.toRotationMatrix();
}

// The share of `points` moved by R that land farther than `tolerance` from every point of the cloud.
float offShare(const pcl::PointCloud<pcl::PointXYZ>& points, const PointSearch& tree, const Eigen::Matrix3f& R, float tolerance)
{
    size_t off = 0;
    for (const auto& p : points.points)
        off += tree.closestWithin(R * p.getVector3fMap(), tolerance) < 0 ? 1 : 0;
    return static_cast<float>(off) / static_cast<float>(std::max<size_t>(1, points.size()));
}

// The smallest distance from any of `points` (moved by t) to the placed cloud.
float gap(const pcl::PointCloud<pcl::PointXYZ>& points, const Eigen::Vector3f& t, const PointSearch& placed)
{
    std::vector<int> nn;
    std::vector<float> d2;
    float best = std::numeric_limits<float>::max();
    for (const auto& p : points.points) {
        placed.nearest(p.getVector3fMap() + t, 1, nn, d2);
        if (!d2.empty()) best = std::min(best, d2[0]);
    }
    return std::sqrt(best);
}

} // namespace

Mesh readOff(const std::string& file)
{
    std::ifstream in(file);
    if (!in) throw std::runtime_error(file + ": cannot be read");
    std::string line;
    if (!contentLine(in, line) || line.find("OFF") == std::string::npos) throw std::runtime_error(file + ": no OFF file");
    std::istringstream header(line.substr(line.find("OFF") + 3));
    size_t nv = 0, nf = 0;
    if (!(header >> nv >> nf)) { // the counts on their own line
        if (!contentLine(in, line)) throw std::runtime_error(file + ": no vertex and face counts");
        std::istringstream counts(line);
        if (!(counts >> nv >> nf)) throw std::runtime_error(file + ": no vertex and face counts");
    }
    Mesh m;
    for (size_t i = 0; i < nv; ++i) {
        Eigen::Vector3f v;
        if (!contentLine(in, line) || !(std::istringstream(line) >> v.x() >> v.y() >> v.z()))
            throw std::runtime_error(file + ": vertex " + std::to_string(i) + " missing");
        m.vertices.push_back(v);
    }
    for (size_t i = 0; i < nf; ++i) {
        if (!contentLine(in, line)) throw std::runtime_error(file + ": face " + std::to_string(i) + " missing");
        std::istringstream face(line);
        size_t n = 0;
        face >> n;
        std::vector<int> ids(n);
        for (int& id : ids)
            if (!(face >> id) || id < 0 || static_cast<size_t>(id) >= nv)
                throw std::runtime_error(file + ": face " + std::to_string(i) + " names no vertex");
        for (size_t k = 2; k < n; ++k)
            m.triangles.emplace_back(ids[0], ids[k - 1], ids[k]);
    }
    return m;
}

FreeformModel makeFreeformModel(const std::string& name, const Mesh& mesh, float size, std::mt19937& rng)
{
    if (mesh.vertices.empty() || mesh.triangles.empty()) throw std::invalid_argument(name + ": an empty mesh");
    FreeformModel fm;
    fm.name = name;
    fm.size = size;
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::max()), hi = -lo;
    for (const auto& v : mesh.vertices)
        lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    const float scale = size / (hi - lo).maxCoeff();
    fm.mesh = mesh;
    for (auto& v : fm.mesh.vertices)
        v = scale * (v - (lo + hi) / 2);
    // Mian et al.'s models are merged from views around the object; so is this one.
    fm.model = scanAround(fm.mesh, rng).points;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    for (const auto& p : fm.model.points)
        centroid += p.getVector3fMap();
    centroid /= static_cast<float>(std::max<size_t>(1, fm.model.size()));
    for (auto& p : fm.model.points)
        p.getVector3fMap() -= centroid;
    for (auto& v : fm.mesh.vertices)
        v -= centroid;
    for (const auto& t : fm.mesh.triangles)
        fm.area += 0.5f * (fm.mesh.vertices[static_cast<size_t>(t.y())] - fm.mesh.vertices[static_cast<size_t>(t.x())])
                              .cross(fm.mesh.vertices[static_cast<size_t>(t.z())] - fm.mesh.vertices[static_cast<size_t>(t.x())])
                              .norm();
    // Symmetries: quarter and half turns about the principal axes that put 98 % of the model within 3 mm of itself.
    fm.symmetries.push_back(Eigen::Matrix4f::Identity());
    Eigen::Matrix3f scatter = Eigen::Matrix3f::Zero();
    for (const auto& p : fm.model.points)
        scatter += p.getVector3fMap() * p.getVector3fMap().transpose();
    const Eigen::Matrix3f axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f>(scatter).eigenvectors();
    const PointSearch tree(fm.model);
    for (int a = 0; a < 3; ++a)
        for (const float turn : {kPi / 2, kPi, 3 * kPi / 2}) {
            const Eigen::Matrix3f R = Eigen::AngleAxisf(turn, axes.col(a)).toRotationMatrix();
            if (offShare(fm.model, tree, R, 0.003f) < 0.02f) fm.symmetries.push_back(homogeneous(R));
        }
    return fm;
}

FreeformScene makeFreeformScene(const std::vector<FreeformModel>& models, int count, Sensor sensor, std::mt19937& rng)
{
    if (count < 1 || static_cast<size_t>(count) > models.size())
        throw std::invalid_argument("a free-form scene needs 1 to " + std::to_string(models.size()) + " objects, not " +
                                    std::to_string(count));
    std::vector<size_t> order(models.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    order.resize(static_cast<size_t>(count));
    // Placement (world frame, z up): each object turned at random, then pushed from a random side toward the
    // centre of those placed, by steps no longer than its gap to them less 2 mm, until it is within 3 mm.
    pcl::PointCloud<pcl::PointXYZ> placed;
    std::vector<Eigen::Matrix4f> world;
    Mesh scene;
    Eigen::Vector3f centre = Eigen::Vector3f::Zero();
    for (size_t k = 0; k < order.size(); ++k) {
        const FreeformModel& m = models[order[k]];
        const Eigen::Matrix3f R = randomRotation(rng);
        pcl::PointCloud<pcl::PointXYZ> body = surfacePoints(m.mesh, 0.003f, rng);
        for (auto& p : body.points)
            p.getVector3fMap() = R * p.getVector3fMap();
        Eigen::Vector3f t = Eigen::Vector3f::Zero();
        if (k > 0) {
            const PointSearch tree(placed);
            for (int attempt = 0; attempt < 20; ++attempt) {
                const float phi = uniformIn(rng, 0, 2 * kPi);
                const Eigen::Vector3f dir = Eigen::Vector3f(std::cos(phi), std::sin(phi), uniformIn(rng, -0.3f, 0.3f)).normalized();
                t = centre + 0.6f * dir;
                bool touching = false;
                for (int step = 0; step < 200 && (t - centre).dot(dir) > -0.3f; ++step) {
                    const float g = gap(body, t, tree);
                    if (g <= 0.003f) {
                        touching = true;
                        break;
                    }
                    t -= std::max(0.0005f, g - 0.002f) * dir;
                }
                if (touching) break;
            }
        }
        const Eigen::Matrix4f T = homogeneous(R, t);
        world.push_back(T);
        for (const auto& p : body.points)
            placed.push_back({p.x + t.x(), p.y + t.y(), p.z + t.z()});
        scene.append(m.mesh, Eigen::Isometry3f(T));
        centre = Eigen::Vector3f::Zero();
        for (const auto& W : world)
            centre += W.topRightCorner<3, 1>();
        centre /= static_cast<float>(world.size());
    }
    // One view from 0.75-0.9 m at an elevation of 20-50 deg, from any side.
    ViewParams vp;
    const float azimuth = uniformIn(rng, 0, 2 * kPi), elevation = uniformIn(rng, 20, 50) * kPi / 180,
                distance = uniformIn(rng, 0.75f, 0.9f);
    vp.target = centre;
    vp.camera = centre + distance * Eigen::Vector3f(std::cos(elevation) * std::cos(azimuth),
                                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    LabelParams none;
    none.sharp_angle_deg = 180;
    FreeformScene fs;
    fs.view = viewOf(scene, sensor, rng, vp, none);
    // The camera frame as viewOf's: x right, y down, z forward.
    const Eigen::Vector3f f = (vp.target - vp.camera).normalized(), r = f.cross(Eigen::Vector3f::UnitZ()).normalized(),
                          d = f.cross(r);
    Eigen::Matrix3f Rc;
    Rc.row(0) = r;
    Rc.row(1) = d;
    Rc.row(2) = f;
    const Eigen::Matrix4f camera = homogeneous(Rc, -Rc * vp.camera); // world -> camera
    // The z-buffer of the true surface: every view point lies on its pixel's ray.
    const float cx = (vp.width - 1) / 2.0f, cy = (vp.height - 1) / 2.0f;
    std::vector<float> zbuf(static_cast<size_t>(vp.width * vp.height), std::numeric_limits<float>::infinity());
    const auto pixel = [&](const Eigen::Vector3f& c) {
        const int u = static_cast<int>(std::lround(cx + vp.focal * c.x() / c.z())),
                  v = static_cast<int>(std::lround(cy + vp.focal * c.y() / c.z()));
        return u < 0 || v < 0 || u >= vp.width || v >= vp.height || c.z() <= 0 ? -1 : v * vp.width + u;
    };
    for (auto& q : fs.view.truth) {
        q = Rc * (q - vp.camera);
        const int i = pixel(q);
        if (i >= 0) zbuf[static_cast<size_t>(i)] = std::min(zbuf[static_cast<size_t>(i)], q.z());
    }
    for (auto& p : fs.view.points.points)
        p.getVector3fMap() = Rc * (p.getVector3fMap() - vp.camera);
    // Mian et al.'s occlusion, 1 - visible area / total area: area-uniform samples (1 mm), a sample seen when it is
    // no farther than the surface its pixel (or a neighbour, for the slopes within a pixel) sees, within 1 mm.
    for (size_t k = 0; k < order.size(); ++k) {
        FreeformInstance inst;
        inst.model = order[k];
        inst.truth = camera * world[k];
        const pcl::PointCloud<pcl::PointXYZ> samples = surfacePoints(models[order[k]].mesh, 0.001f, rng);
        size_t seen = 0;
        for (const auto& s : samples.points) {
            const Eigen::Vector3f c = inst.truth.topLeftCorner<3, 3>() * s.getVector3fMap() + inst.truth.topRightCorner<3, 1>();
            const int i = pixel(c);
            if (i < 0 || !std::isfinite(zbuf[static_cast<size_t>(i)])) continue;
            float far = 0;
            for (int dv = -1; dv <= 1; ++dv)
                for (int du = -1; du <= 1; ++du) {
                    const int j = i + dv * vp.width + du;
                    if (j >= 0 && j < vp.width * vp.height && std::isfinite(zbuf[static_cast<size_t>(j)])) far = std::max(far, zbuf[static_cast<size_t>(j)]);
                }
            seen += c.z() <= std::min(far, zbuf[static_cast<size_t>(i)] + 0.01f) + 0.001f ? 1 : 0;
        }
        inst.occlusion = 1 - static_cast<float>(seen) / static_cast<float>(std::max<size_t>(1, samples.size()));
        fs.instances.push_back(inst);
    }
    return fs;
}

std::vector<FreeformModel> freeformBenchmarkModels(const std::string& dir, unsigned seed)
{
    const std::pair<const char*, float> entries[] = {{"dino", 0.28f}, {"camel", 0.24f}, {"elephant", 0.22f}, {"cow", 0.20f}, {"lion", 0.18f}};
    std::vector<FreeformModel> models;
    std::mt19937 rng(seed);
    for (const auto& [name, size] : entries)
        models.push_back(makeFreeformModel(name, readOff(dir + "/" + name + ".off"), size, rng));
    return models;
}

FreeformScene freeformBenchmarkScene(const std::vector<FreeformModel>& models, unsigned seed, int i, Sensor sensor)
{
    std::mt19937 rng(seed * 1000u + 700u + static_cast<unsigned>(i));
    return makeFreeformScene(models, 4 + i % 2, sensor, rng);
}

} // namespace smx::datasets
