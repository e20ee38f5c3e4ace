#include <smx/datasets/multiview.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace smx::datasets {

using namespace smx::multiview;

namespace {

using simulator::Color;
using simulator::Shape;
using simulator::ShapeType;

constexpr double kPi = 3.14159265358979;
constexpr uint32_t kObjectLabel = 1;
constexpr uint32_t kCheckerLabel = 1000; // + 24 camera + patch

Shape box(double sx, double sy, double sz, Color c, const Eigen::Vector3d& at = Eigen::Vector3d::Zero(), double yaw = 0)
{
    Shape s;
    s.type = ShapeType::Box;
    s.size = {sx, sy, sz};
    s.pose.position = at + Eigen::Vector3d(0, 0, sz / 2);
    s.pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    s.color = c;
    return s;
}

Shape cylinder(double r, double h, Color c, const Eigen::Vector3d& at = Eigen::Vector3d::Zero())
{
    Shape s;
    s.type = ShapeType::Cylinder;
    s.radius = r;
    s.height = h;
    s.pose.position = at + Eigen::Vector3d(0, 0, h / 2);
    s.color = c;
    return s;
}

Shape sphere(double r, Color c)
{
    Shape s;
    s.type = ShapeType::Sphere;
    s.radius = r;
    s.pose.position = {0, 0, r};
    s.color = c;
    return s;
}

// A box open at the top: a bottom and four walls of thickness t.
std::vector<Shape> openBox(double sx, double sy, double sz, double t, Color c)
{
    return {box(sx, sy, t, c), box(t, sy, sz, c, {-(sx - t) / 2, 0, 0}), box(t, sy, sz, c, {(sx - t) / 2, 0, 0}),
            box(sx - 2 * t, t, sz, c, {0, -(sy - t) / 2, 0}), box(sx - 2 * t, t, sz, c, {0, (sy - t) / 2, 0})};
}

// A tube (a hollow cylinder) of twelve wall boxes around the z axis.
std::vector<Shape> tube(double r, double h, double t, Color c)
{
    std::vector<Shape> out;
    const double width = 2 * r * std::tan(kPi / 12) + t;
    for (int k = 0; k < 12; ++k) {
        const double a = 2 * kPi * k / 12;
        out.push_back(box(t, width, h, c, {(r - t / 2) * std::cos(a), (r - t / 2) * std::sin(a), 0}, a));
    }
    return out;
}

Shape textured(Shape s, simulator::Texture::Type type, Color second, double period)
{
    s.texture.type = type;
    s.texture.color = second;
    s.texture.period = period;
    return s;
}

const Color kRed{190, 40, 40}, kGreen{50, 150, 60}, kBlue{40, 70, 180}, kYellow{225, 200, 40}, kOrange{230, 120, 30},
    kPurple{120, 60, 150}, kWhite{235, 235, 230}, kGrey{130, 130, 130}, kBrown{140, 95, 55}, kTeal{40, 150, 150},
    kBlack{45, 45, 50}, kPink{230, 140, 170};

std::vector<CatalogueObject> makeCatalogue()
{
    std::vector<CatalogueObject> c;
    const auto add = [&](std::string name, std::string group, std::vector<Shape> shapes, bool can_lie) {
        CatalogueObject o;
        o.id = static_cast<int>(c.size());
        o.name = std::move(name);
        o.group = std::move(group);
        o.shapes = std::move(shapes);
        o.can_lie = can_lie;
        c.push_back(std::move(o));
    };
    // Same shape, different colours; and the same colour in a slightly different shape.
    for (const auto& [n, col] : std::vector<std::pair<std::string, Color>>{{"red", kRed}, {"green", kGreen}, {"blue", kBlue}, {"yellow", kYellow}})
        add("box 10x6x4 " + n, "box 10x6x4", {box(0.10, 0.06, 0.04, col)}, true);
    add("box 10x6x5 red", "red boxes", {box(0.10, 0.06, 0.05, kRed)}, true);
    add("box 11x6x4 red", "red boxes", {box(0.11, 0.06, 0.04, kRed)}, true);
    for (const auto& [n, col] : std::vector<std::pair<std::string, Color>>{{"orange", kOrange}, {"purple", kPurple}, {"white", kWhite}})
        add("cube 6 " + n, "cube 6", {box(0.06, 0.06, 0.06, col)}, true);
    add("cube 6.5 orange", "orange cubes", {box(0.065, 0.065, 0.065, kOrange)}, true);
    for (const auto& [n, col] : std::vector<std::pair<std::string, Color>>{{"red", kRed}, {"blue", kBlue}, {"green", kGreen}})
        add("cylinder r3 h10 " + n, "cylinder r3 h10", {cylinder(0.03, 0.10, col)}, true);
    add("cylinder r3.5 h10 blue", "blue cylinders", {cylinder(0.035, 0.10, kBlue)}, true);
    add("cylinder r3 h12 blue", "blue cylinders", {cylinder(0.03, 0.12, kBlue)}, true);
    add("can r4 h5 yellow", "can r4 h5", {cylinder(0.04, 0.05, kYellow)}, false);
    add("can r4 h5 grey", "can r4 h5", {cylinder(0.04, 0.05, kGrey)}, false);
    add("can r4.5 h5 yellow", "yellow cans", {cylinder(0.045, 0.05, kYellow)}, false);
    add("open box 10x8x6 brown", "open box 10x8x6", openBox(0.10, 0.08, 0.06, 0.005, kBrown), false);
    add("open box 10x8x6 blue", "open box 10x8x6", openBox(0.10, 0.08, 0.06, 0.005, kBlue), false);
    add("open box 10x8x7.5 brown", "brown open boxes", openBox(0.10, 0.08, 0.075, 0.005, kBrown), false);
    add("tube r3.5 h8 red", "tube r3.5 h8", tube(0.035, 0.08, 0.005, kRed), false);
    add("tube r3.5 h8 white", "tube r3.5 h8", tube(0.035, 0.08, 0.005, kWhite), false);
    const auto lBlock = [](double arm, Color col) {
        return std::vector<Shape>{box(0.10, 0.05, 0.03, col), box(0.03, 0.05, arm, col, {0.035, 0, 0.03})};
    };
    add("L block green", "L block", lBlock(0.05, kGreen), false);
    add("L block red", "L block", lBlock(0.05, kRed), false);
    add("L block green, taller", "green L blocks", lBlock(0.07, kGreen), false);
    const auto tBlock = [](Color col) {
        return std::vector<Shape>{box(0.03, 0.03, 0.08, col), box(0.11, 0.03, 0.02, col, {0, 0, 0.08})};
    };
    add("T block blue", "T block", tBlock(kBlue), false);
    add("T block yellow", "T block", tBlock(kYellow), false);
    add("ball r3.5 red", "ball r3.5", {sphere(0.035, kRed)}, false);
    add("ball r3.5 green", "ball r3.5", {sphere(0.035, kGreen)}, false);
    add("ball r3.5 blue", "ball r3.5", {sphere(0.035, kBlue)}, false);
    add("ball r4 red", "red balls", {sphere(0.04, kRed)}, false);
    const auto bottle = [](Color col) {
        return std::vector<Shape>{cylinder(0.03, 0.08, col), cylinder(0.012, 0.04, col, {0, 0, 0.08})};
    };
    add("bottle white", "bottle", bottle(kWhite), false);
    add("bottle green", "bottle", bottle(kGreen), false);
    add("box 10x6x4 red, white stripes", "textured boxes",
        {textured(box(0.10, 0.06, 0.04, kRed), simulator::Texture::Type::Stripes, kWhite, 0.015)}, true);
    add("box 10x6x4 blue, white checker", "textured boxes",
        {textured(box(0.10, 0.06, 0.04, kBlue), simulator::Texture::Type::Checker, kWhite, 0.02)}, true);
    add("bar 16x3x3 grey", "bar 16x3x3", {box(0.16, 0.03, 0.03, kGrey)}, true);
    add("bar 16x3x3 black", "bar 16x3x3", {box(0.16, 0.03, 0.03, kBlack)}, true);
    add("box 8x8x3 teal", "flat boxes", {box(0.08, 0.08, 0.03, kTeal)}, true);
    add("box 8x8x3 pink", "flat boxes", {box(0.08, 0.08, 0.03, kPink)}, true);
    return c;
}

// The lowest point of the shapes turned by R (object frame): for putting them on the table.
// Points bounding each part (a box's corners, a cylinder's rims, a sphere's poles and equator), object frame.
std::vector<Eigen::Vector3d> outline(const std::vector<Shape>& shapes)
{
    std::vector<Eigen::Vector3d> out;
    for (const Shape& s : shapes) {
        const Eigen::Isometry3d T = s.pose.isometry();
        std::vector<Eigen::Vector3d> corners;
        if (s.type == ShapeType::Sphere) {
            for (int a = 0; a < 3; ++a)
                for (double sign : {-1.0, 1.0})
                    corners.push_back(sign * s.radius * Eigen::Vector3d::Unit(a));
        } else if (s.type == ShapeType::Box) {
            for (int k = 0; k < 8; ++k)
                corners.emplace_back((k & 1 ? 0.5 : -0.5) * s.size.x(), (k & 2 ? 0.5 : -0.5) * s.size.y(),
                                     (k & 4 ? 0.5 : -0.5) * s.size.z());
        } else {
            for (int k = 0; k < 32; ++k)
                for (double h : {-0.5, 0.5})
                    corners.emplace_back(s.radius * std::cos(2 * kPi * k / 32), s.radius * std::sin(2 * kPi * k / 32), h * s.height);
        }
        for (const auto& p : corners)
            out.push_back(T * p);
    }
    return out;
}

double lowestZ(const std::vector<Shape>& shapes, const Eigen::Matrix3d& R)
{
    double z = 1e9;
    for (const Eigen::Vector3d& p : outline(shapes))
        z = std::min(z, (R * p).z());
    return z;
}

uint64_t mix(uint64_t a, uint64_t b)
{
    uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
    x ^= x >> 31;
    return x * 0xBF58476D1CE4E5B9ull;
}

} // namespace

const char* lightingName(Lighting l)
{
    return l == Lighting::Standard ? "standard" : l == Lighting::Dark ? "dark" : "bright";
}

const std::vector<CatalogueObject>& catalogue()
{
    static const std::vector<CatalogueObject> c = makeCatalogue();
    return c;
}

Rig makeRig()
{
    Rig r;
    const double azimuth[3] = {-90, 32, 147}; // deg: 122, 115 and 123 deg apart
    for (int k = 0; k < 3; ++k) {
        const double a = azimuth[k] * kPi / 180;
        simulator::Camera& c = r.cameras[static_cast<size_t>(k)];
        c.width = 320;
        c.height = 240;
        c.fx = c.fy = 525;
        c.cx = 159.5;
        c.cy = 119.5;
        c.pose = simulator::Camera::lookAt(Eigen::Vector3d(0.75 * std::cos(a), 0.75 * std::sin(a), 0.55),
                                           Eigen::Vector3d(0, 0, 0.03));
    }
    r.response[0] = Eigen::Matrix3f::Identity();
    r.response[1] << 0.95f, 0.05f, 0.0f, 0.03f, 0.92f, 0.05f, 0.0f, 0.04f, 1.02f;
    r.response[2] << 1.05f, 0.0f, 0.03f, 0.04f, 1.0f, 0.0f, 0.02f, 0.06f, 0.88f;
    return r;
}

Eigen::Vector3d objectCentre(const CatalogueObject& object)
{
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : outline(object.shapes))
        box.extend(p);
    return box.center();
}

CheckerPlacement checkerPlacement(const Rig& rig, int camera)
{
    const Eigen::Vector3d eye = rig.cameras.at(static_cast<size_t>(camera)).pose.translation();
    const Eigen::Vector2d toward = eye.head<2>().normalized(), side(-toward.y(), toward.x());
    CheckerPlacement c;
    c.centre = (0.19 * toward + 0.12 * side).cast<float>();
    c.yaw = static_cast<float>(std::atan2(toward.y(), toward.x()));
    return c;
}

Sample renderSample(const CatalogueObject& object, Lighting lighting, int index, const Rig& rig, const SampleOptions& o)
{
    Sample s;
    s.object = object.id;
    s.lighting = lighting;
    s.index = index;
    std::mt19937_64 rng(mix(mix(o.seed, static_cast<uint64_t>(object.id)), static_cast<uint64_t>(lighting) * 1000 + static_cast<uint64_t>(index)));
    std::uniform_real_distribution<double> u(0, 1);
    // The pose: a resting side (boxes and cylinders may lie), a turn about z, a place in the workspace.
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (object.can_lie) {
        const int side = static_cast<int>(u(rng) * 3);
        if (side == 1) R = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
        if (side == 2) R = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    }
    R = Eigen::AngleAxisd(2 * kPi * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
    s.pose.linear() = R;
    s.pose.translation() = Eigen::Vector3d(0.08 * (u(rng) - 0.5), 0.08 * (u(rng) - 0.5), -lowestZ(object.shapes, R));
    std::vector<simulator::WorldShape> world;
    simulator::Table table;
    world.push_back({Shape{ShapeType::Box, table.size, 0, 0, table.pose, table.color, table.texture}, 0});
    for (const Shape& part : object.shapes) {
        if (!o.object) break;
        simulator::WorldShape w{part, kObjectLabel};
        w.shape.pose = simulator::Pose::fromIsometry(s.pose * part.pose.isometry());
        world.push_back(w);
    }
    // A checker in front of each camera, beside the workspace, facing it: 6 x 4 patches of 2.2 cm.
    for (int k = 0; k < 3 && o.checker; ++k) {
        const CheckerPlacement c = checkerPlacement(rig, k);
        const std::array<Eigen::Vector3f, 24> at = checkerPatchCentres(c);
        for (size_t p = 0; p < 24; ++p) {
            const Rgb ref = checkerReference()[p];
            Shape patch = box(c.patch, c.patch, c.thickness, Color{static_cast<uint8_t>(ref.x()), static_cast<uint8_t>(ref.y()), static_cast<uint8_t>(ref.z())},
                              Eigen::Vector3d(at[p].x(), at[p].y(), 0), c.yaw);
            world.push_back({patch, kCheckerLabel + static_cast<uint32_t>(24 * k) + static_cast<uint32_t>(p)});
        }
    }
    // The light: the condition's level and colour cast, varying a little from sample to sample.
    float gain = 1.0f;
    Eigen::Vector3f cast(1, 1, 1);
    if (lighting == Lighting::Dark) gain = 0.45f, cast = {0.95f, 1.0f, 1.1f};
    if (lighting == Lighting::Bright) gain = 1.5f, cast = {1.08f, 1.0f, 0.9f};
    gain *= static_cast<float>(0.9 + 0.2 * u(rng));
    for (int k = 0; k < 3; ++k)
        cast[k] *= static_cast<float>(0.97 + 0.06 * u(rng));
    for (int k = 0; k < 3; ++k) {
        simulator::NoiseOptions noise;
        noise.seed = mix(rng(), static_cast<uint64_t>(k));
        simulator::Renderer renderer(rig.cameras[static_cast<size_t>(k)], noise);
        const simulator::RenderedCloud cloud = renderer.render(world);
        const Eigen::Matrix3f light = rig.response[static_cast<size_t>(k)] * (gain * cast).asDiagonal();
        View& v = s.views[static_cast<size_t>(k)];
        v.camera_pose = rig.cameras[static_cast<size_t>(k)].pose.cast<float>();
        std::array<Eigen::Vector3d, 24> sum;
        sum.fill(Eigen::Vector3d::Zero());
        std::array<int, 24> count{};
        if (o.organized) {
            v.width = cloud.width, v.height = cloud.height;
            v.xyz = cloud.xyz;
            v.rgb.assign(cloud.rgb.size(), 0);
        }
        for (size_t i = 0; i < cloud.labels.size(); ++i) {
            const Eigen::Vector3f p(cloud.xyz[3 * i], cloud.xyz[3 * i + 1], cloud.xyz[3 * i + 2]);
            if (!p.allFinite()) continue;
            const Rgb seen = (light * Rgb(cloud.rgb[3 * i], cloud.rgb[3 * i + 1], cloud.rgb[3 * i + 2])).cwiseMin(255.0f).array().round();
            v.points.push_back({p, seen});
            if (o.organized)
                for (size_t c = 0; c < 3; ++c)
                    v.rgb[3 * i + c] = static_cast<uint8_t>(seen[static_cast<Eigen::Index>(c)]);
            const uint32_t label = cloud.labels[i];
            if (label == kObjectLabel) ++v.object_pixels;
            if (label >= kCheckerLabel + 24u * static_cast<uint32_t>(k) && label < kCheckerLabel + 24u * static_cast<uint32_t>(k + 1)) {
                const size_t patch = label - kCheckerLabel - 24u * static_cast<uint32_t>(k);
                sum[patch] += seen.cast<double>();
                ++count[patch];
            }
        }
        v.checker_seen = o.checker;
        for (size_t p = 0; p < 24; ++p) {
            if (count[p] < 6) v.checker_seen = false;
            v.checker[p] = count[p] > 0 ? Rgb((sum[p] / count[p]).cast<float>()) : Rgb(Rgb::Zero());
        }
    }
    return s;
}

ViewInput viewInput(const View& view)
{
    ViewInput in;
    in.points = view.points;
    in.camera_pose = view.camera_pose;
    if (view.checker_seen) in.checker = view.checker;
    return in;
}

std::vector<ViewInput> viewInputs(const Sample& sample)
{
    std::vector<ViewInput> in;
    for (const View& v : sample.views)
        in.push_back(viewInput(v));
    return in;
}

} // namespace smx::datasets
