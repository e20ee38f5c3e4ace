#include <smx/simulator/scene.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <set>
#include <sstream>

namespace smx::simulator {

Eigen::Isometry3d Pose::isometry() const
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = orientation.normalized().toRotationMatrix();
    T.translation() = position;
    return T;
}

Pose Pose::fromIsometry(const Eigen::Isometry3d& T)
{
    Pose p;
    p.position = T.translation();
    p.orientation = Eigen::Quaterniond(T.rotation()).normalized();
    return p;
}

const char* toString(ShapeType t)
{
    static const char* const names[] = {"box", "cylinder", "sphere"}; // in the order of ShapeType
    const size_t i = size_t(t);
    return i < std::size(names) ? names[i] : "?";
}

bool Texture::second(const Eigen::Vector3d& local) const
{
    // A quarter period off the shape's centre, so that the faces of a box whose size is a multiple of
    // the period do not lie on a boundary.
    auto cell = [&](double v) { return static_cast<long>(std::floor(v / period + 0.25)); };
    switch (type) {
    case Type::Checker:
        return ((cell(local.x()) + cell(local.y()) + cell(local.z())) & 1) != 0;
    case Type::Stripes:
        return (cell(local.x()) & 1) != 0;
    case Type::None:
        break;
    }
    return false;
}

double Shape::volume() const
{
    switch (type) {
    case ShapeType::Box:
        return size.x() * size.y() * size.z();
    case ShapeType::Cylinder:
        return M_PI * radius * radius * height;
    case ShapeType::Sphere:
        return 4.0 / 3.0 * M_PI * radius * radius * radius;
    }
    return 0;
}

Eigen::Vector3d Shape::halfExtents() const
{
    switch (type) {
    case ShapeType::Box:
        return 0.5 * size;
    case ShapeType::Cylinder:
        return Eigen::Vector3d(radius, radius, 0.5 * height);
    case ShapeType::Sphere:
        return Eigen::Vector3d::Constant(radius);
    }
    return Eigen::Vector3d::Zero();
}

Bounds objectBounds(const Object& o)
{
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const Shape& sh : o.shapes) {
        const Eigen::Vector3d c = sh.pose.position, h = sh.halfExtents();
        lo = lo.cwiseMin(c - h);
        hi = hi.cwiseMax(c + h);
    }
    if (o.shapes.empty()) return {};
    return {0.5 * (lo + hi), hi - lo};
}

Bounds objectBounds(const Scene& scene, uint32_t id)
{
    for (const Object& o : scene.objects)
        if (o.id == id) return objectBounds(o);
    throw std::out_of_range("no object with id " + std::to_string(id));
}

GraspPoses graspPoses(const Scene& scene, const GraspSpec& g)
{
    for (const Object& o : scene.objects) {
        if (o.id != g.object) continue;
        const Eigen::Isometry3d grasp = o.pose.isometry() * g.grasp.isometry();
        Eigen::Isometry3d pre = grasp;
        pre.translation() -= g.pregraspDistance * grasp.linear().col(0);
        return {Pose::fromIsometry(pre), Pose::fromIsometry(grasp)};
    }
    throw std::out_of_range("grasp " + g.name + ": no object with id " + std::to_string(g.object));
}

namespace {

constexpr double kMaxObjectId = 65533; // 65534 and 65535 label the hand and the arm (hand.h)

// Reads YAML nodes, naming source, line and key in every error.
class Reader
{
  public:
    explicit Reader(std::string source) : source_(std::move(source)) {}

    [[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& what) const
    {
        std::ostringstream s;
        s << source_;
        if (at.IsDefined() && at.Mark().line >= 0) s << ":" << at.Mark().line + 1 << ":" << at.Mark().column + 1;
        s << ": key '" << key << "': " << what;
        throw SceneError(s.str());
    }

    void checkKeys(const YAML::Node& map, const std::string& key, const std::set<std::string>& allowed) const
    {
        if (!map.IsMap()) fail(map, key, "expected a map");
        for (const auto& kv : map) {
            const std::string k = kv.first.as<std::string>();
            if (!allowed.count(k)) {
                std::string list;
                for (const auto& a : allowed)
                    list += (list.empty() ? "" : ", ") + a;
                fail(kv.first, join(key, k), "unknown key (allowed: " + list + ")");
            }
        }
    }

    static std::string join(const std::string& parent, const std::string& k)
    {
        return parent.empty() ? k : parent + "." + k;
    }

    double number(const YAML::Node& n, const std::string& key, double lo, double hi) const
    {
        double v = 0;
        if (!n.IsScalar()) fail(n, key, "expected a number");
        try {
            v = n.as<double>();
        } catch (const YAML::Exception&) {
            fail(n, key, "expected a number, got '" + n.Scalar() + "'");
        }
        if (!std::isfinite(v) || v < lo || v > hi) {
            std::ostringstream s;
            s << "value " << v << " out of range [" << lo << ", " << hi << "]";
            fail(n, key, s.str());
        }
        return v;
    }

    std::vector<double> numbers(const YAML::Node& n, const std::string& key, size_t count, double lo, double hi) const
    {
        if (!n.IsSequence() || n.size() != count)
            fail(n, key, "expected a list of " + std::to_string(count) + " numbers");
        std::vector<double> v;
        for (size_t i = 0; i < count; ++i)
            v.push_back(number(n[i], key + "[" + std::to_string(i) + "]", lo, hi));
        return v;
    }

    Eigen::Vector3d vec3(const YAML::Node& n, const std::string& key, double lo = -100, double hi = 100) const
    {
        auto v = numbers(n, key, 3, lo, hi);
        return {v[0], v[1], v[2]};
    }

    Color color(const YAML::Node& n, const std::string& key) const
    {
        auto v = numbers(n, key, 3, 0, 255);
        return {static_cast<uint8_t>(v[0]), static_cast<uint8_t>(v[1]), static_cast<uint8_t>(v[2])};
    }

    // texture: {type: checker | stripes, color: [r, g, b], period: m}
    Texture texture(const YAML::Node& n, const std::string& key) const
    {
        if (!n.IsMap()) fail(n, key, "expected a map {type: checker or stripes, color: [r, g, b], period: m}");
        checkKeys(n, key, {"type", "color", "period"});
        Texture t;
        if (!n["type"]) fail(n, join(key, "type"), "missing (checker or stripes)");
        const std::string type = n["type"].Scalar();
        if (type == "checker")
            t.type = Texture::Type::Checker;
        else if (type == "stripes")
            t.type = Texture::Type::Stripes;
        else
            fail(n["type"], join(key, "type"), "unknown texture type '" + type + "' (checker or stripes)");
        if (n["color"]) t.color = color(n["color"], join(key, "color"));
        if (n["period"]) t.period = number(n["period"], join(key, "period"), 1e-3, 10);
        return t;
    }

    // position: [x, y, z] and rpy_deg: [roll, pitch, yaw] (extrinsic x, y, z), both optional.
    Pose pose(const YAML::Node& map, const std::string& key, const Pose& def = {}) const
    {
        Pose p = def;
        if (map["position"]) p.position = vec3(map["position"], join(key, "position"));
        if (map["rpy_deg"]) {
            Eigen::Vector3d r = vec3(map["rpy_deg"], join(key, "rpy_deg"), -360, 360) * (M_PI / 180.0);
            p.orientation = Eigen::AngleAxisd(r.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(r.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(r.x(), Eigen::Vector3d::UnitX());
        }
        return p;
    }

    Shape shape(const YAML::Node& n, const std::string& key, const Color& defColor, const Texture& defTexture) const
    {
        checkKeys(n, key, {"type", "size", "radius", "height", "position", "rpy_deg", "color", "texture"});
        Shape s;
        s.color = defColor;
        s.texture = defTexture;
        if (!n["type"]) fail(n, join(key, "type"), "missing (box, cylinder or sphere)");
        const std::string type = n["type"].Scalar();
        auto need = [&](const char* k) {
            if (!n[k]) fail(n, join(key, k), std::string("missing, required for a ") + type);
            return n[k];
        };
        if (type == "box") {
            s.type = ShapeType::Box;
            s.size = vec3(need("size"), join(key, "size"), 1e-3, 10);
        } else if (type == "cylinder") {
            s.type = ShapeType::Cylinder;
            s.radius = number(need("radius"), join(key, "radius"), 1e-3, 10);
            s.height = number(need("height"), join(key, "height"), 1e-3, 10);
        } else if (type == "sphere") {
            s.type = ShapeType::Sphere;
            s.radius = number(need("radius"), join(key, "radius"), 1e-3, 10);
        } else {
            fail(n["type"], join(key, "type"), "unknown shape type '" + type + "' (box, cylinder or sphere)");
        }
        s.pose = pose(n, key);
        if (n["color"]) s.color = color(n["color"], join(key, "color"));
        if (n["texture"]) s.texture = texture(n["texture"], join(key, "texture"));
        return s;
    }

    Object object(const YAML::Node& n, const std::string& key, uint32_t defaultId) const
    {
        checkKeys(n, key, {"id", "name", "position", "rpy_deg", "mass", "friction", "color", "texture", "shapes"});
        Object o;
        o.id = n["id"] ? static_cast<uint32_t>(number(n["id"], join(key, "id"), 1, kMaxObjectId)) : defaultId;
        o.name = n["name"] ? n["name"].Scalar() : "object" + std::to_string(o.id);
        o.pose = pose(n, key);
        if (n["mass"]) o.mass = number(n["mass"], join(key, "mass"), 1e-4, 1000);
        if (n["friction"]) o.friction = number(n["friction"], join(key, "friction"), 0, 10);
        Color c{200, 200, 200};
        if (n["color"]) c = color(n["color"], join(key, "color"));
        Texture tex;
        if (n["texture"]) tex = texture(n["texture"], join(key, "texture"));
        const YAML::Node shapes = n["shapes"];
        if (!shapes) fail(n, join(key, "shapes"), "missing (a list of at least one shape)");
        if (!shapes.IsSequence() || shapes.size() == 0)
            fail(shapes, join(key, "shapes"), "expected a list of at least one shape");
        for (size_t i = 0; i < shapes.size(); ++i)
            o.shapes.push_back(shape(shapes[i], join(key, "shapes") + "[" + std::to_string(i) + "]", c, tex));
        return o;
    }

    Scene scene(const YAML::Node& root) const
    {
        if (!root.IsMap()) fail(root, "", "a scene file is a map with keys name, table, objects");
        checkKeys(root, "", {"name", "table", "objects", "backdrop", "grasps"});
        Scene s;
        s.name = root["name"] ? root["name"].Scalar() : "";
        if (const YAML::Node t = root["table"]) {
            checkKeys(t, "table", {"size", "position", "rpy_deg", "color", "texture", "friction"});
            if (t["size"]) s.table.size = vec3(t["size"], "table.size", 1e-2, 100);
            s.table.pose.position.z() = -0.5 * s.table.size.z();
            s.table.pose = pose(t, "table", s.table.pose);
            if (t["color"]) s.table.color = color(t["color"], "table.color");
            if (t["texture"]) s.table.texture = texture(t["texture"], "table.texture");
            if (t["friction"]) s.table.friction = number(t["friction"], "table.friction", 0, 10);
        }
        const YAML::Node objs = root["objects"];
        if (!objs) fail(root, "objects", "missing (a list of objects)");
        if (!objs.IsSequence()) fail(objs, "objects", "expected a list of objects");
        std::set<uint32_t> ids;
        for (size_t i = 0; i < objs.size(); ++i) {
            const std::string key = "objects[" + std::to_string(i) + "]";
            Object o = object(objs[i], key, static_cast<uint32_t>(i + 1));
            if (!ids.insert(o.id).second)
                fail(objs[i]["id"] ? objs[i]["id"] : objs[i], join(key, "id"), "duplicate id " + std::to_string(o.id));
            s.objects.push_back(std::move(o));
        }
        if (const YAML::Node b = root["backdrop"]) {
            if (!b.IsSequence()) fail(b, "backdrop", "expected a list of shapes");
            for (size_t i = 0; i < b.size(); ++i)
                s.backdrop.push_back(shape(b[i], "backdrop[" + std::to_string(i) + "]", {180, 180, 180}, {}));
        }
        if (const YAML::Node g = root["grasps"]) {
            if (!g.IsSequence()) fail(g, "grasps", "expected a list of grasps");
            for (size_t i = 0; i < g.size(); ++i)
                s.grasps.push_back(grasp(g[i], "grasps[" + std::to_string(i) + "]", ids));
        }
        return s;
    }

    // {name, object, position, rpy_deg (palm pose in the object's frame), pregrasp_distance, speed,
    //  expect: success | collision}
    GraspSpec grasp(const YAML::Node& n, const std::string& key, const std::set<uint32_t>& ids) const
    {
        checkKeys(n, key, {"name", "object", "position", "rpy_deg", "pregrasp_distance", "speed", "expect"});
        GraspSpec g;
        g.name = n["name"] ? n["name"].Scalar() : key;
        if (!n["object"]) fail(n, join(key, "object"), "missing (the id of the object to grasp)");
        g.object = static_cast<uint32_t>(number(n["object"], join(key, "object"), 1, kMaxObjectId));
        if (!ids.count(g.object))
            fail(n["object"], join(key, "object"), "no object with id " + std::to_string(g.object));
        g.grasp = pose(n, key);
        if (n["pregrasp_distance"])
            g.pregraspDistance = number(n["pregrasp_distance"], join(key, "pregrasp_distance"), 0, 1);
        if (n["speed"]) g.speed = number(n["speed"], join(key, "speed"), 1e-3, 1);
        if (n["expect"]) {
            const std::string e = n["expect"].Scalar();
            if (e != "success" && e != "collision")
                fail(n["expect"], join(key, "expect"), "expected success or collision, got '" + e + "'");
            g.expectSuccess = e == "success";
        }
        return g;
    }

  private:
    std::string source_;
};

} // namespace

Scene parseScene(const std::string& yaml, const std::string& source)
{
    YAML::Node root;
    try {
        root = YAML::Load(yaml);
    } catch (const YAML::ParserException& e) {
        throw SceneError(source + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                         ": YAML syntax error: " + e.msg);
    }
    return Reader(source).scene(root);
}

Scene loadScene(const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw SceneError(path + ": cannot open scene file");
    std::stringstream ss;
    ss << in.rdbuf();
    Scene s = parseScene(ss.str(), path);
    if (s.name.empty()) {
        const auto slash = path.find_last_of('/');
        std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
        s.name = base.substr(0, base.find_last_of('.'));
    }
    return s;
}

// ---------------------------------------------------------------------------------------------
// Random scenes. std::mt19937_64's output is fixed by the standard (distributions are not), so
// the numbers below are drawn from its raw output: the same seed gives the same scene everywhere.

namespace {

class Rng
{
  public:
    explicit Rng(uint64_t seed) : g_(seed) {}
    double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(g_() >> 11) * 0x1.0p-53; }
    int integer(int lo, int hi) { return lo + static_cast<int>(g_() % static_cast<uint64_t>(hi - lo + 1)); }
    Color color()
    {
        static const Color palette[] = {{200, 30, 30}, {30, 160, 40},  {30, 60, 200},  {220, 200, 30},
                                        {200, 90, 20}, {140, 40, 160}, {30, 170, 170}, {240, 240, 240},
                                        {90, 60, 40},  {230, 120, 170}};
        return palette[integer(0, 9)];
    }

  private:
    std::mt19937_64 g_;
};

Shape box(double x, double y, double z, const Color& c, Eigen::Vector3d at = Eigen::Vector3d::Zero())
{
    Shape s;
    s.type = ShapeType::Box;
    s.size = {x, y, z};
    s.color = c;
    s.pose.position = at;
    return s;
}

// Shapes with the object frame at the centre of its footprint, bottom at z = 0; returns its radius.
double randomShapes(Rng& r, Object& o)
{
    const Color c = r.color();
    switch (r.integer(0, 5)) {
    case 0:
    case 1: {
        double x = r.uniform(0.04, 0.12), y = r.uniform(0.04, 0.12), z = r.uniform(0.03, 0.15);
        o.shapes.push_back(box(x, y, z, c, {0, 0, z / 2}));
        return 0.5 * std::hypot(x, y);
    }
    case 2: {
        Shape s;
        s.type = ShapeType::Cylinder;
        s.radius = r.uniform(0.025, 0.05);
        s.height = r.uniform(0.05, 0.15);
        s.color = c;
        s.pose.position = {0, 0, s.height / 2};
        o.shapes.push_back(s);
        return s.radius;
    }
    case 3: {
        Shape s;
        s.type = ShapeType::Sphere;
        s.radius = r.uniform(0.025, 0.045);
        s.color = c;
        s.pose.position = {0, 0, s.radius};
        o.shapes.push_back(s);
        return s.radius;
    }
    case 4: { // step: a low box with a taller one on its back half
        double x = r.uniform(0.08, 0.14), y = r.uniform(0.05, 0.09), z = r.uniform(0.03, 0.06);
        o.shapes.push_back(box(x, y, z, c, {0, 0, z / 2}));
        o.shapes.push_back(box(x / 2, y, z, c, {x / 4, 0, 1.5 * z}));
        return 0.5 * std::hypot(x, y);
    }
    default: { // T: a bar on a post
        double w = r.uniform(0.1, 0.14), t = r.uniform(0.03, 0.045), z = r.uniform(0.03, 0.05);
        o.shapes.push_back(box(w, t, z, c, {0, (w - t) / 2 - t / 2, z / 2}));
        o.shapes.push_back(box(t, w - t, z, c, {0, -t / 2, z / 2}));
        return 0.5 * w * 1.2;
    }
    }
}

} // namespace

Scene randomScene(uint64_t seed, const RandomSceneOptions& opt)
{
    Rng r(seed * 0x9E3779B97F4A7C15ull + 1);
    Scene s;
    s.name = "random_" + std::to_string(seed);
    const int n = r.integer(opt.minObjects, std::max(opt.minObjects, opt.maxObjects));
    std::vector<std::pair<Eigen::Vector2d, double>> placed;
    for (int i = 0; i < n; ++i) {
        Object o;
        o.id = static_cast<uint32_t>(i + 1);
        o.name = "random" + std::to_string(o.id);
        const double radius = randomShapes(r, o);
        o.mass = r.uniform(0.1, 0.5);
        o.friction = r.uniform(0.4, 0.7);
        bool ok = false;
        for (int attempt = 0; attempt < 200 && !ok; ++attempt) {
            Eigen::Vector2d p(r.uniform(-opt.areaX / 2, opt.areaX / 2), r.uniform(-opt.areaY / 2, opt.areaY / 2));
            ok = true;
            for (const auto& [q, rq] : placed)
                ok = ok && (p - q).norm() > radius + rq + 0.01;
            if (ok) {
                placed.push_back({p, radius});
                o.pose.position = {p.x(), p.y(), s.table.topZ() + 0.002};
                o.pose.orientation = Eigen::AngleAxisd(r.uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ());
            }
        }
        if (ok) s.objects.push_back(std::move(o));
    }
    return s;
}

} // namespace smx::simulator
