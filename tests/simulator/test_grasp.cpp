// Issue 5's simulator: the hand model, colour images from the head camera with ego-motion, grasp
// execution with physics, object motions, and the grasp scenes' claims (config/scenes/grasp_*.yaml).
// SMX_SIM_DUMP=<dir> writes the rendered images there as PPM.
#include <smx/simulator/grasp.h>
#include <smx/simulator/renderer.h>

#include <catch2/catch.hpp>

#include "scene_path.h"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

using namespace smx::simulator;
using smx::test::graspScenePath;

namespace {

const std::vector<std::string> kGraspScenes{"grasp_can", "grasp_box", "grasp_tall_box", "grasp_cup", "grasp_juice"};

void dump(const RenderedImage& img, const std::string& name)
{
    const char* dir = std::getenv("SMX_SIM_DUMP");
    if (!dir) return;
    std::ofstream f(std::string(dir) + "/" + name + ".ppm", std::ios::binary);
    f << "P6\n" << img.width << " " << img.height << "\n255\n";
    f.write(reinterpret_cast<const char*>(img.rgb.data()), static_cast<std::streamsize>(img.rgb.size()));
}

// Pixel of a world point in the camera, or (-1, -1) behind it.
Eigen::Vector2i project(const Camera& c, const Eigen::Vector3d& world)
{
    const Eigen::Vector3d p = c.pose.inverse() * world;
    if (p.z() <= 0) return {-1, -1};
    return {static_cast<int>(std::lround(c.fx * p.x() / p.z() + c.cx)),
            static_cast<int>(std::lround(c.fy * p.y() / p.z() + c.cy))};
}

struct Run
{
    GraspReport report;
    double objectMoved = 0; // m, object 1's frame
};

Run runGrasp(const Scene& scene, const GraspSpec& g)
{
    World w(scene);
    w.settle(2.0);
    const Pose before = w.pose(g.object);
    GraspRunner runner(w);
    const GraspPoses p = graspPoses(scene, g);
    REQUIRE(runner.start({p.pregrasp, p.grasp, g.speed, 7}).empty());
    const auto done = runner.runToEnd(10.0);
    REQUIRE(done.size() == 1);
    Run r{done.front(), (w.pose(g.object).position - before.position).norm()};
    CHECK(r.report.seq == 7);
    CHECK((w.handPose().position - p.grasp.position).norm() < 1e-6);
    return r;
}

// Scene `name` with the hand at its first grasp's pregrasp, or at the grasp itself.
std::unique_ptr<World> handAtFirstGrasp(const std::string& name, bool atGrasp)
{
    const Scene scene = loadScene(graspScenePath(name));
    auto w = std::make_unique<World>(scene);
    const GraspPoses p = graspPoses(scene, scene.grasps.front());
    w->placeHand(atGrasp ? p.grasp : p.pregrasp);
    return w;
}

} // namespace

TEST_CASE("hand geometry: thumb opposes the fingers, fingertips and marker follow the palm pose", "[hand]")
{
    HandGeometry h;
    const auto tips = h.fingertips();
    REQUIRE(tips.size() == h.fingers());
    REQUIRE(tips.size() >= 3);
    CHECK(tips[0].y() < 0); // the thumb on −y
    for (size_t i = 1; i < tips.size(); ++i)
        CHECK(tips[i].y() > 0);
    Eigen::Isometry3d palm = Eigen::Isometry3d::Identity();
    palm.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    palm.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
    const auto moved = h.fingertips(palm);
    CHECK((moved[0] - palm * tips[0]).norm() < 1e-12);
    CHECK((h.markerCentre(palm) - palm * h.marker).norm() < 1e-12);
    CHECK(h.holds(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.04, 0, 0)));
    CHECK_FALSE(h.holds(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.1, 0, 0)));     // beyond the fingertips
    CHECK_FALSE(h.holds(Eigen::Isometry3d::Identity(), Eigen::Vector3d(0.04, 0.05, 0))); // on a finger's axis
    CHECK(h.partAt(Eigen::Isometry3d::Identity(), tips[0]) == 0);
    CHECK(h.partAt(Eigen::Isometry3d::Identity(), tips[2]) == 2);
    CHECK(h.partAt(Eigen::Isometry3d::Identity(), Eigen::Vector3d(-0.01, 0, 0)) == -1);
}

TEST_CASE("colour image: size, backdrop, red wrist marker and blue fingertips where they project", "[image]")
{
    const Scene scene = loadScene(graspScenePath("grasp_can"));
    World w(scene);
    const GraspPoses p = graspPoses(scene, scene.grasps.front());
    w.placeHand(p.grasp);
    Renderer r; // the default camera, as the simulator's
    const RenderedImage img = r.renderImage(w.shapes(), {0, 0, 0});
    dump(img, "grasp_can_hand");
    REQUIRE(img.width == 640);
    REQUIRE(img.height == 480);
    REQUIRE(img.rgb.size() == 3 * 640 * 480);
    auto px = [&](const Eigen::Vector2i& uv) {
        REQUIRE(uv.x() >= 0);
        REQUIRE(uv.y() >= 0);
        REQUIRE(uv.x() < 640);
        REQUIRE(uv.y() < 480);
        const size_t i = static_cast<size_t>(uv.y()) * 640 + static_cast<size_t>(uv.x());
        return std::make_tuple(img.rgb[3 * i], img.rgb[3 * i + 1], img.rgb[3 * i + 2], img.labels[i]);
    };
    const Eigen::Isometry3d palm = p.grasp.isometry();
    {
        const auto [R, G, B, label] = px(project(r.camera(), w.handGeometry().markerCentre(palm)));
        INFO("marker " << int(R) << " " << int(G) << " " << int(B));
        CHECK(label == kHandLabel);
        CHECK(R > 120);
        CHECK(G < 60);
        CHECK(B < 60);
    }
    int blueTips = 0;
    for (const Eigen::Vector3d& tip : w.handGeometry().fingertips(palm)) {
        const auto [R, G, B, label] = px(project(r.camera(), tip));
        // The thumb is behind the can from this camera: only visible tips are blue.
        if (label == kHandLabel && B > 120 && R < 60 && G < 90) ++blueTips;
    }
    CHECK(blueTips >= 2);
    // Backdrop: the top rows see the wall, textured (both colours), nothing is background.
    size_t background = 0;
    std::set<int> topColours;
    for (size_t i = 0; i < 640u * 480u; ++i)
        background += img.rgb[3 * i] == 0 && img.rgb[3 * i + 1] == 0 && img.rgb[3 * i + 2] == 0 ? 1 : 0;
    for (int u = 0; u < 640; ++u)
        topColours.insert(img.rgb[3 * u] / 40);
    CHECK(background == 0);
    CHECK(topColours.size() >= 2);
    // The arm is in view and labelled.
    size_t arm = 0;
    for (uint32_t l : img.labels)
        arm += l == kArmLabel ? 1 : 0;
    CHECK(arm > 500);
}

TEST_CASE("colour image: ego-motion moves the head camera a little and changes the image", "[image]")
{
    const Scene scene = loadScene(graspScenePath("grasp_box"));
    World w(scene);
    const EgoMotion ego;
    const Eigen::Isometry3d base = Camera().pose;
    Renderer r;
    r.setPose(ego.pose(base, 0.3));
    const RenderedImage a = r.renderImage(w.shapes());
    r.setPose(ego.pose(base, 0.3 + 1.0 / 15));
    const RenderedImage b = r.renderImage(w.shapes());
    size_t changed = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i)
        changed += a.rgb[i] != b.rgb[i] ? 1 : 0;
    CHECK(changed > a.rgb.size() / 50); // flow everywhere: texture edges move all over the image
    // "A little": within a few degrees and centimetres at any time.
    for (double t = 0; t < 4; t += 0.1) {
        const Eigen::Isometry3d d = base.inverse() * ego.pose(base, t);
        CHECK(Eigen::AngleAxisd(d.rotation()).angle() < 2.0 * M_PI / 180);
        CHECK(d.translation().norm() < 0.01);
    }
    CHECK((ego.pose(base, 0.3).translation() - ego.pose(base, 0.4).translation()).norm() > 1e-4);
}

TEST_CASE("colour image: VGA rendering time of a grasp scene with hand and arm", "[image][timing]")
{
    const std::unique_ptr<World> w = handAtFirstGrasp("grasp_can", false);
    Renderer r;
    r.setThreads(2);
    const auto shapes = w->shapes();
    r.renderImage(shapes); // warm up
    // Milliseconds per image, over five.
    const auto msPerImage = [&] {
        const int frames = 5;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < frames; ++i)
            r.renderImage(shapes);
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / frames;
    };
    const double ms = msPerImage();
    r.setThreads(1);
    const double ms1 = msPerImage();
    WARN("image: " << ms << " ms per 640x480 frame on 2 threads, " << ms1 << " ms on 1 (grasp_can, " << shapes.size()
                   << " shapes)");
    CHECK(ms < 200); // the target is well under 100 ms; generous here because other builds share the machine
}

TEST_CASE("the same image for any number of render threads", "[image]")
{
    const std::unique_ptr<World> w = handAtFirstGrasp("grasp_juice", true);
    Renderer r;
    r.setThreads(1);
    const RenderedImage a = r.renderImage(w->shapes());
    r.setThreads(3);
    const RenderedImage b = r.renderImage(w->shapes());
    CHECK(a.rgb == b.rgb);
    CHECK(a.labels == b.labels);
}

TEST_CASE("grasp scenes: every grasp does what the scene says (5 objects x 6 grasp poses)", "[grasp]")
{
    std::ostringstream summary;
    int successes = 0, collisions = 0;
    for (const std::string& name : kGraspScenes) {
        const Scene scene = loadScene(graspScenePath(name));
        REQUIRE(scene.grasps.size() >= 5);
        REQUIRE(scene.backdrop.size() >= 1);
        for (const GraspSpec& g : scene.grasps) {
            INFO(name << " " << g.name);
            const Run r = runGrasp(scene, g);
            INFO(r.report.message);
            CHECK(r.report.reached);
            bool touchedTarget = false;
            for (const HandTouch& t : r.report.firstTouches)
                touchedTarget = touchedTarget || t.object == g.object;
            if (g.expectSuccess) {
                CHECK(r.report.success);
                CHECK_FALSE(touchedTarget);
                CHECK(r.objectMoved < 1e-3);
                successes += r.report.success ? 1 : 0;
            } else {
                CHECK_FALSE(r.report.success);
                CHECK(touchedTarget);
                CHECK(r.objectMoved > 0.01); // pushed away
                collisions += !r.report.success && touchedTarget ? 1 : 0;
            }
            summary << "\n  " << name << " " << g.name << ": " << r.report.message << "; object moved "
                    << r.objectMoved * 100 << " cm";
        }
    }
    WARN("grasps: " << successes << " succeed, " << collisions << " collide" << summary.str());
}

TEST_CASE("grasp: a fingertip that touches an object pushes it (physics)", "[grasp]")
{
    const Scene scene = loadScene(graspScenePath("grasp_can"));
    const GraspSpec* g = nullptr;
    for (const GraspSpec& s : scene.grasps)
        if (s.name == "finger_hits") g = &s;
    REQUIRE(g);
    const Run r = runGrasp(scene, *g);
    REQUIRE(!r.report.firstTouches.empty());
    CHECK(r.report.firstTouches.front().object == 1);
    CHECK(r.report.firstTouches.front().part >= 1); // a finger, not the thumb or the palm
    CHECK(r.objectMoved > 0.01);
    CHECK_FALSE(r.report.success);
}

TEST_CASE("grasp: speed 0 stops the hand midway, a new command retreats and approaches again", "[grasp]")
{
    const Scene scene = loadScene(graspScenePath("grasp_can"));
    World w(scene);
    w.settle(2.0);
    GraspRunner runner(w);
    const GraspPoses p = graspPoses(scene, scene.grasps.front());
    runner.start({p.pregrasp, p.grasp, 0.05, 1});
    CHECK(runner.advance(1.0).empty()); // 5 of the 10 cm
    const auto stopped = runner.start({p.pregrasp, p.grasp, 0, 2});
    REQUIRE(stopped.size() == 2);
    CHECK(stopped[0].seq == 1);
    CHECK(stopped[0].interrupted);
    CHECK_FALSE(stopped[0].reached);
    CHECK(stopped[1].seq == 2);
    const Eigen::Vector3d at = w.handPose().position;
    CHECK((at - p.pregrasp.position).norm() == Approx(0.05).margin(0.002));
    runner.advance(0.5);
    CHECK((w.handPose().position - at).norm() < 1e-9); // stays
    // Retreat 2 cm along the approach and approach again: one command, pre-grasp = the retreat point.
    Pose retreat = Pose::fromIsometry(w.handPose().isometry());
    retreat.position -= 0.02 * (p.grasp.position - p.pregrasp.position).normalized();
    CHECK(runner.start({retreat, p.grasp, 0.05, 3}).empty());
    const auto done = runner.runToEnd(10);
    REQUIRE(done.size() == 1);
    CHECK(done[0].seq == 3);
    CHECK(done[0].success);
    CHECK(done[0].duration == Approx((0.02 + 0.07) / 0.05).margin(0.02));
}

TEST_CASE("object motion: moves the object by the displacement, on the table and at angles to it", "[motion]")
{
    const Scene scene = loadScene(graspScenePath("grasp_can"));
    for (const Eigen::Vector3d& d :
         {Eigen::Vector3d(0.002, 0, 0), Eigen::Vector3d(0.005, 0, 0), Eigen::Vector3d(0.010, 0, 0),
          Eigen::Vector3d(0, 0.005, 0), Eigen::Vector3d(0.0035, 0.0035, 0), Eigen::Vector3d(0, 0, 0.005)}) {
        INFO(d.transpose());
        World w(scene);
        w.settle(2.0);
        GraspRunner runner(w);
        const Pose before = w.pose(1), other = w.pose(2);
        runner.moveObject({1, d, 0.5});
        CHECK(runner.motionActive());
        runner.advance(0.25);
        CHECK((w.pose(1).position - before.position - 0.5 * d).norm() < 0.5e-3); // half way at half time
        runner.advance(0.25);
        CHECK_FALSE(runner.active());
        CHECK((w.pose(1).position - before.position - d).norm() < 1e-3);
        CHECK((w.pose(2).position - other.position).norm() < 1e-4); // the distractor stays
        if (d.z() == 0) {                                           // on the table it stays where it was put
            w.settle(2.0);
            CHECK((w.pose(1).position - before.position - d).norm() < 1e-3);
        }
    }
    World w(scene);
    GraspRunner runner(w);
    CHECK_THROWS_AS(runner.moveObject({99, Eigen::Vector3d::UnitX(), 1}), std::out_of_range);
}

TEST_CASE("object motion: a distractor moves elsewhere in view", "[motion]")
{
    const Scene scene = loadScene(graspScenePath("grasp_box"));
    World w(scene);
    w.settle(2.0);
    GraspRunner runner(w);
    Renderer r;
    const RenderedImage a = r.renderImage(w.shapes());
    const Pose before = w.pose(2);
    runner.moveObject({2, Eigen::Vector3d(0.05, -0.03, 0), 1.0});
    runner.runToEnd(5);
    CHECK((w.pose(2).position - before.position - Eigen::Vector3d(0.05, -0.03, 0)).norm() < 1e-3);
    const RenderedImage b = r.renderImage(w.shapes());
    size_t changed = 0;
    for (size_t i = 0; i < a.labels.size(); ++i)
        changed += a.labels[i] != b.labels[i] ? 1 : 0;
    CHECK(changed > 200);
}
