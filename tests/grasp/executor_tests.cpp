#include <smx/grasp/executor.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace smx::grasp;

namespace {

Eigen::Isometry3d at(double x, double y, double z)
{
    Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
    p.translation() = Eigen::Vector3d(x, y, z);
    return p;
}

// A hand approaching along +x: palm at `palm`, thumb at -y, two fingers at +y, tips 6 cm ahead.
std::vector<Eigen::Vector3d> tips(const Eigen::Isometry3d& palm)
{
    const Eigen::Vector3d c = palm.translation();
    return {c + Eigen::Vector3d(0.06, -0.03, 0), c + Eigen::Vector3d(0.06, 0.03, 0.01), c + Eigen::Vector3d(0.07, 0.03, -0.01)};
}

double angleDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b)
{
    return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180 / M_PI;
}

}  // namespace

TEST_CASE("executor: approach, collision, retreat with half the offset, approach the corrected pose, success")
{
    Executor e;
    const Motion first = e.start(at(0, 0, 0.1), at(0.1, 0, 0.1));
    CHECK(first.approach);
    CHECK(first.to.isApprox(at(0.1, 0, 0.1)));
    CHECK(e.phase() == Executor::Phase::Approaching);

    const Eigen::Isometry3d hand = at(0.06, 0, 0.1); // where the collision was seen
    const auto r = e.onCollision(hand, tips(hand), 1);
    REQUIRE(r);
    CHECK(r->correction.attempt == 1);
    CHECK(r->correction.fingertip == 1);
    CHECK(r->correction.strategy == Strategy::Rotation);
    CHECK(angleDeg(r->correction.grasp, at(0.1, 0, 0.1)) == Approx(25));
    CHECK_FALSE(r->retreat.approach);
    CHECK(r->retreat.via.translation().isApprox(Eigen::Vector3d(0.04, 0, 0.1)));
    CHECK(r->retreat.to.translation().isApprox(Eigen::Vector3d(0.02, 0, 0.1)));
    CHECK(angleDeg(r->retreat.to, hand) == Approx(12.5));
    CHECK(e.phase() == Executor::Phase::Retreating);
    // What the detector still reports while the hand backs off is not a new collision.
    CHECK_FALSE(e.onCollision(r->retreat.via, tips(r->retreat.via), 1));
    CHECK(e.collisions() == 1);

    const auto again = e.onMotionEnded(true, false, r->retreat.to);
    REQUIRE(again);
    CHECK(again->approach);
    CHECK(again->via.isApprox(r->retreat.to));
    CHECK(again->to.isApprox(r->correction.grasp));
    CHECK_FALSE(e.onMotionEnded(true, true, again->to));
    CHECK(e.phase() == Executor::Phase::Done);
    CHECK(e.succeeded());
    CHECK(e.reached());
    CHECK(e.corrections() == 1);
    CHECK(e.message() == "grasped after 1 correction(s)");
}

TEST_CASE("executor: with the object's pose the corrected grasp follows the object the collision pushed")
{
    ExecutorParams p;
    p.strategy = Strategy::Translation;
    Executor e(p);
    const Eigen::Isometry3d object = at(0.15, 0, 0.1);
    e.start(at(0, 0, 0.1), at(0.1, 0, 0.1), object);
    const Eigen::Isometry3d hand = at(0.06, 0, 0.1);
    const auto r = e.onCollision(hand, tips(hand), 1); // the finger at (+3, +1) cm: 25 mm towards it
    REQUIRE(r);
    CHECK(r->correction.grasp.translation().isApprox(Eigen::Vector3d(0.1, 0.0, 0.1) +
                                                      0.025 * Eigen::Vector3d(0, 3, 1).normalized()));
    // The push moved the object 3 cm along the approach and turned it by 10 degrees.
    const Eigen::Isometry3d pushed = at(0.18, 0, 0.1) * Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitZ());
    e.onObject(pushed);
    const auto again = e.onMotionEnded(true, false, r->retreat.to);
    REQUIRE(again);
    const Eigen::Isometry3d expected = pushed * object.inverse() * r->correction.grasp;
    CHECK(again->to.isApprox(expected));
    CHECK(e.grasp().isApprox(expected));
    // Without an object at the start, object poses change nothing.
    Executor plain(p);
    plain.start(at(0, 0, 0.1), at(0.1, 0, 0.1));
    plain.onObject(pushed);
    CHECK(plain.grasp().isApprox(at(0.1, 0, 0.1)));
}

TEST_CASE("executor: corrections add up, and after max_corrections the grasp is given up")
{
    ExecutorParams p;
    p.strategy = Strategy::Translation;
    p.max_corrections = 4;
    Executor e(p);
    Motion m = e.start(at(0, 0, 0.1), at(0.1, 0, 0.1));
    for (int k = 1; k <= 4; ++k) {
        // The collision halfway along the current approach, the thumb (at -y) touching.
        Eigen::Isometry3d hand = m.via;
        hand.translation() = 0.5 * (m.via.translation() + m.to.translation());
        const auto r = e.onCollision(hand, tips(hand), 0);
        REQUIRE(r);
        CHECK(r->correction.attempt == k);
        // Each correction 25 mm more towards the thumb (the approach tilts a little as the grasp moves).
        CHECK(r->correction.grasp.translation().y() == Approx(-0.025 * k).margin(0.002 * k));
        const auto next = e.onMotionEnded(true, false, r->retreat.to);
        REQUIRE(next);
        m = *next;
    }
    const Eigen::Isometry3d hand = at(0.06, -0.1, 0.1);
    CHECK_FALSE(e.onCollision(hand, tips(hand), 0));
    CHECK(e.phase() == Executor::Phase::Done);
    CHECK_FALSE(e.succeeded());
    CHECK(e.collisions() == 5);
    CHECK(e.corrections() == 4);
    CHECK(e.message() == "collision 5 after 4 corrections: giving up");
}

TEST_CASE("executor: an unknown fingertip is taken as the one farthest ahead, an approach that ends short fails")
{
    Executor e;
    e.start(at(0, 0, 0.1), at(0.1, 0, 0.1));
    const Eigen::Isometry3d hand = at(0.05, 0, 0.1);
    const auto r = e.onCollision(hand, tips(hand), -1);
    REQUIRE(r);
    CHECK(r->correction.fingertip == 2);
    REQUIRE(e.onMotionEnded(true, false, r->retreat.to));
    CHECK_FALSE(e.onMotionEnded(false, false, hand));
    CHECK_FALSE(e.succeeded());
    CHECK_FALSE(e.reached());
    CHECK(e.message() == "the approach ended before the grasp pose");
}
