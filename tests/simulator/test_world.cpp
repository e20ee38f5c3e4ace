#include <smx/simulator/world.h>

#include <catch2/catch.hpp>

#include "scene_path.h"

#include <algorithm>

using namespace smx::simulator;
using smx::test::scenePath;

namespace {
// A cube of edge `edge` standing at (x, y) on the table, axis-aligned.
Object cube(uint32_t id, double x, double y, double edge = 0.08)
{
    Object o;
    o.id = id;
    o.pose.position = {x, y, 0.0005};
    Shape s;
    s.size = {edge, edge, edge};
    s.pose.position = {0, 0, edge / 2};
    o.shapes.push_back(s);
    o.mass = 0.2;
    o.friction = 0.5;
    return o;
}
} // namespace

TEST_CASE("objects fall onto the table and settle", "[world]")
{
    Scene s;
    s.objects.push_back(cube(1, 0, 0));
    World w(s);
    const SettleResult r = w.settle(5.0);
    CHECK(r.settled);
    CHECK(r.time < 2.0);
    const Pose p = w.pose(1);
    CHECK(p.position.z() == Approx(0.0).margin(0.002)); // frame at the footprint: on the table top
    CHECK(p.position.head<2>().norm() < 1e-3);
}

TEST_CASE("every scene settles within the time limit", "[world]")
{
    for (const char* name : {"one_box", "two_boxes", "boxes_in_row", "l_shape", "step", "t_shape", "mug", "flat_object",
                             "primitives", "clutter"}) {
        INFO(name);
        World w(loadScene(scenePath(name)));
        const SettleResult r = w.settle(5.0);
        CHECK(r.settled);
        // Nothing fell over or off: every object stays near where the scene put it.
        for (const Object& o : w.scene().objects)
            CHECK((w.pose(o.id).position - o.pose.position).norm() < 0.03);
    }
}

TEST_CASE("the world is deterministic", "[world]")
{
    const Scene s = loadScene(scenePath("clutter"));
    PushParams p;
    p.contact = {-0.22, 0.06, 0.05};
    p.direction = {1, 0, 0};
    p.distance = 0.12;
    auto run = [&] {
        World w(s);
        w.settle();
        w.push(p);
        return w.poses();
    };
    const auto a = run(), b = run();
    for (const auto& [id, pose] : a) {
        CHECK(pose.position == b.at(id).position);
        CHECK(pose.orientation.coeffs() == b.at(id).orientation.coeffs());
    }
}

TEST_CASE("a push moves a box along the push by the distance minus the contact offset", "[world][push]")
{
    Scene s;
    s.objects.push_back(cube(1, 0, 0));
    World w(s);
    w.settle();
    const Pose before = w.pose(1);
    PushParams p;
    const double offset = 0.02; // the pusher starts 2 cm in front of the face at x = -0.04
    p.contact = {-0.04 - offset, 0, 0.03};
    p.direction = {1, 0, 0};
    p.distance = 0.12;
    p.speed = 0.1;
    const PushOutcome o = w.push(p);
    const Eigen::Vector3d moved = w.pose(1).position - before.position;
    WARN("box moved " << moved.transpose() << " m for a push of " << p.distance << " m, offset " << offset << " m");
    CHECK(o.distanceMoved == Approx(0.12));
    CHECK(o.touched.count(1) == 1);
    CHECK(o.settle.settled);
    CHECK(moved.x() == Approx(p.distance - offset).margin(0.02));
    CHECK(std::abs(moved.y()) < 0.01);
    CHECK(std::abs(moved.z()) < 0.002);
    REQUIRE(o.handPoses.size() >= 3);
    CHECK(o.handPoses.front().position.x() == Approx(p.contact.x() - p.pusherRadius));
    CHECK(o.handPoses.back().position.x() == Approx(p.contact.x() - p.pusherRadius + p.distance));
}

TEST_CASE("a push that hits nothing moves nothing", "[world][push]")
{
    World w(loadScene(scenePath("two_boxes")));
    w.settle();
    const auto before = w.poses();
    PushParams p;
    p.contact = {0.0, -0.3, 0.03};
    p.direction = {0, -1, 0};
    p.distance = 0.1;
    const PushOutcome o = w.push(p);
    CHECK(o.touched.empty());
    CHECK(o.distanceMoved == Approx(0.1));
    for (const auto& [id, pose] : w.poses())
        CHECK((pose.position - before.at(id).position).norm() < 1e-4);
}

TEST_CASE("two boxes in a row both move", "[world][push]")
{
    World w(loadScene(scenePath("boxes_in_row")));
    w.settle();
    const auto before = w.poses();
    PushParams p;
    p.contact = {-0.10, 0, 0.03};
    p.direction = {1, 0, 0};
    p.distance = 0.10;
    const PushOutcome o = w.push(p);
    const auto after = w.poses();
    const double d1 = after.at(1).position.x() - before.at(1).position.x();
    const double d2 = after.at(2).position.x() - before.at(2).position.x();
    WARN("first box moved " << d1 << " m, second " << d2 << " m");
    CHECK(d1 > 0.07);
    CHECK(d2 > 0.05); // 2 cm gap
    CHECK(o.touched.count(1) == 1);
}

TEST_CASE("a push into the side of a tall box tips it over", "[world][push]")
{
    Scene s;
    Object o = cube(1, 0, 0);
    o.shapes[0].size = {0.04, 0.04, 0.20};
    o.shapes[0].pose.position.z() = 0.10;
    s.objects.push_back(o);
    World w(s);
    w.settle();
    PushParams p;
    p.contact = {-0.02, 0, 0.18};
    p.direction = {1, 0, 0};
    p.distance = 0.15;
    p.speed = 0.2;
    w.push(p);
    const Eigen::Vector3d up = w.pose(1).orientation * Eigen::Vector3d::UnitZ();
    CHECK(up.z() < 0.5); // lies on its side now
}

TEST_CASE("ground-truth contacts along a push: the pusher touches the first box, the first box the second",
          "[world][push][contacts]")
{
    // boxes_in_row: two 8 cm boxes 2 cm apart on x; the push starts 2 cm before the first.
    World w(loadScene(scenePath("boxes_in_row")));
    w.settle();
    CHECK(w.contacts().empty()); // resting on the table, which is background, 2 cm apart
    PushParams p;
    p.contact = {-0.12, 0, 0.03};
    p.direction = {1, 0, 0};
    p.distance = 0.10;
    const PushOutcome o = w.push(p);
    REQUIRE(o.contacts.size() == o.handPoses.size());
    const auto has = [](const ContactPairs& c, std::pair<uint32_t, uint32_t> q) {
        return std::find(c.begin(), c.end(), q) != c.end();
    };
    // Not touching at the start (2 cm before the face), touching later; the boxes touch each other
    // only after the first was pushed across the gap, and only while the pusher drives it.
    CHECK_FALSE(has(o.contacts.front(), {1, kPusherLabel}));
    size_t firstPusher = o.contacts.size(), firstBoxes = o.contacts.size();
    for (size_t k = 0; k < o.contacts.size(); ++k) {
        for (const auto& [a, b] : o.contacts[k]) {
            CHECK(a < b);
            CHECK((a == 1 || a == 2));
        }
        if (has(o.contacts[k], {1, kPusherLabel}) && firstPusher == o.contacts.size()) firstPusher = k;
        if (has(o.contacts[k], {1, 2}) && firstBoxes == o.contacts.size()) firstBoxes = k;
    }
    CHECK(firstPusher < o.contacts.size());
    CHECK(firstBoxes < o.contacts.size());
    CHECK(firstPusher < firstBoxes);
    CHECK_FALSE(has(o.contacts.front(), {1, 2}));
}
