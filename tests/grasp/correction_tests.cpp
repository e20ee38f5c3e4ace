#include <smx/grasp/correction.h>

#include <catch2/catch.hpp>

#include <cmath>

using namespace smx::grasp;

namespace {

const Eigen::Vector3d kPalm(0.1, 0.2, 0.3);
const Eigen::Vector3d kApproach(1, 0, 0);
// A fingertip 6 cm ahead of the palm and 3 cm to its side (+y): it hits the object first.
const Eigen::Vector3d kFinger = kPalm + Eigen::Vector3d(0.06, 0.03, 0);

double deg(const Eigen::Vector3d& rotation) { return rotation.norm() * 180.0 / M_PI; }

Eigen::Isometry3d handAt(const Eigen::Vector3d& p)
{
    Eigen::Isometry3d h = Eigen::Isometry3d::Identity();
    h.translation() = p;
    return h;
}

// Where the fingertip goes when the hand (about its centre) takes the offset.
Eigen::Vector3d fingerAfter(const Offset& o)
{
    const Eigen::Isometry3d moved = applyOffset(handAt(kPalm), o);
    return moved * (kFinger - kPalm);
}

}  // namespace

TEST_CASE("translation: 25 mm towards the colliding finger, perpendicular to the approach")
{
    std::mt19937 rng(1);
    const Offset o = correctiveOffset(Strategy::Translation, kPalm, kApproach, kFinger, {}, rng);
    CHECK(o.rotation.norm() == 0);
    CHECK(o.translation.x() == Approx(0).margin(1e-12));
    CHECK(o.translation.y() == Approx(0.025));
    CHECK(o.translation.z() == Approx(0).margin(1e-12));
}

TEST_CASE("rotation: 25 degrees about the axis perpendicular to approach and finger, turning it out and back")
{
    std::mt19937 rng(1);
    const Offset o = correctiveOffset(Strategy::Rotation, kPalm, kApproach, kFinger, {}, rng);
    CHECK(deg(o.rotation) == Approx(25));
    CHECK(o.rotation.normalized().dot(kApproach) == Approx(0).margin(1e-12));
    CHECK(o.rotation.normalized().dot(Eigen::Vector3d::UnitY()) == Approx(0).margin(1e-12));
    CHECK(o.translation.norm() == 0);
    const Eigen::Vector3d f = fingerAfter(o);
    CHECK(f.y() > kFinger.y() + 0.01); // outwards, past the object's side
    CHECK(f.x() < kFinger.x());        // and back from it
    CHECK((f - kPalm).norm() == Approx((kFinger - kPalm).norm())); // a rotation about the hand centre
}

TEST_CASE("combined: 15 degrees and 10 mm, the same directions as the two alone")
{
    std::mt19937 rng(1);
    const Offset c = correctiveOffset(Strategy::Combined, kPalm, kApproach, kFinger, {}, rng);
    const Offset r = correctiveOffset(Strategy::Rotation, kPalm, kApproach, kFinger, {}, rng);
    const Offset t = correctiveOffset(Strategy::Translation, kPalm, kApproach, kFinger, {}, rng);
    CHECK(deg(c.rotation) == Approx(15));
    CHECK(c.translation.norm() == Approx(0.010));
    CHECK(c.rotation.normalized().dot(r.rotation.normalized()) == Approx(1));
    CHECK(c.translation.normalized().dot(t.translation.normalized()) == Approx(1));
}

TEST_CASE("the thumb on the other side gives the opposite corrections")
{
    std::mt19937 rng(1);
    const Eigen::Vector3d thumb = kPalm + Eigen::Vector3d(0.06, -0.03, 0);
    const Offset t = correctiveOffset(Strategy::Translation, kPalm, kApproach, thumb, {}, rng);
    CHECK(t.translation.y() == Approx(-0.025));
    const Offset r = correctiveOffset(Strategy::Rotation, kPalm, kApproach, thumb, {}, rng);
    const Offset rf = correctiveOffset(Strategy::Rotation, kPalm, kApproach, kFinger, {}, rng);
    CHECK(r.rotation.normalized().dot(rf.rotation.normalized()) == Approx(-1));
}

TEST_CASE("random rotation: 25 degrees about axes that differ, reproducible by seed")
{
    std::mt19937 a(7), b(7);
    const Offset o1 = correctiveOffset(Strategy::RandomRotation, kPalm, kApproach, kFinger, {}, a);
    const Offset o2 = correctiveOffset(Strategy::RandomRotation, kPalm, kApproach, kFinger, {}, a);
    const Offset again = correctiveOffset(Strategy::RandomRotation, kPalm, kApproach, kFinger, {}, b);
    CHECK(deg(o1.rotation) == Approx(25));
    CHECK(deg(o2.rotation) == Approx(25));
    CHECK(o1.translation.norm() == 0);
    CHECK(std::abs(o1.rotation.normalized().dot(o2.rotation.normalized())) < 0.999);
    CHECK(o1.rotation.isApprox(again.rotation));
}

TEST_CASE("offsets add up when applied one after the other, and a fraction applies part of one")
{
    std::mt19937 rng(1);
    const Offset t = correctiveOffset(Strategy::Translation, kPalm, kApproach, kFinger, {}, rng);
    const Eigen::Isometry3d grasp = handAt(kPalm);
    const Eigen::Isometry3d twice = applyOffset(applyOffset(grasp, t), t);
    CHECK((twice.translation() - grasp.translation()).y() == Approx(0.05));
    const Offset r = correctiveOffset(Strategy::Rotation, kPalm, kApproach, kFinger, {}, rng);
    const Eigen::AngleAxisd half(applyOffset(grasp, r, 0.5).linear());
    CHECK(half.angle() * 180 / M_PI == Approx(12.5));
    CHECK(applyOffset(grasp, r).translation().isApprox(grasp.translation())); // about the hand centre
}

TEST_CASE("retreat: 2 cm straight back, then 2 cm more with half of the offset")
{
    std::mt19937 rng(1);
    const Offset r = correctiveOffset(Strategy::Combined, kPalm, kApproach, kFinger, {}, rng);
    const std::vector<Eigen::Isometry3d> w = retreat(handAt(kPalm), kApproach, r, {});
    REQUIRE(w.size() == 2);
    CHECK(w[0].translation().isApprox(kPalm - Eigen::Vector3d(0.02, 0, 0)));
    CHECK(w[0].linear().isApprox(Eigen::Matrix3d::Identity()));
    CHECK(w[1].translation().isApprox(kPalm - Eigen::Vector3d(0.04, 0, 0) + 0.5 * r.translation));
    CHECK(Eigen::AngleAxisd(w[1].linear()).angle() * 180 / M_PI == Approx(7.5));
}

TEST_CASE("bad input: a fingertip on the approach axis, an unknown strategy name")
{
    std::mt19937 rng(1);
    CHECK_THROWS_WITH(correctiveOffset(Strategy::Rotation, kPalm, kApproach, kPalm + Eigen::Vector3d(0.05, 0, 0), {}, rng),
                      Catch::Contains("lies on the approach axis"));
    CHECK_THROWS_WITH(strategyFromString("twist"),
                      "unknown strategy 'twist' (known: random_rotation, translation, rotation, combined)");
    CHECK(strategyFromString("combined") == Strategy::Combined);
}

TEST_CASE("rotation about the grasp centre: the pivot stays, the palm swings; the palm pivot keeps the palm")
{
    std::mt19937 rng(1);
    const Offset r = correctiveOffset(Strategy::Rotation, kPalm, kApproach, kFinger, {}, rng);
    Eigen::Isometry3d grasp = handAt(kPalm);
    grasp.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(); // H not the world
    const Eigen::Vector3d centre(0.07, 0, 0); // between thumb and fingertips, in H
    const Eigen::Isometry3d aboutCentre = applyOffset(grasp, r, 1.0, centre);
    CHECK((aboutCentre * centre).isApprox(grasp * centre, 1e-9));
    // The palm moves on a circle of 7 cm by 25 degrees: 2 * 0.07 * sin(12.5 deg) = 3.03 cm.
    CHECK((aboutCentre.translation() - grasp.translation()).norm() == Approx(0.0303).margin(2e-4));
    CHECK(Eigen::AngleAxisd(aboutCentre.linear() * grasp.linear().transpose()).angle() * 180 / M_PI == Approx(25.0));
    // About the palm (the default), the grasp centre is the one that moves, by the same 3.03 cm.
    const Eigen::Isometry3d aboutPalm = applyOffset(grasp, r);
    CHECK(aboutPalm.translation().isApprox(grasp.translation()));
    CHECK(((aboutPalm * centre) - (grasp * centre)).norm() == Approx(0.0303).margin(2e-4));
    CHECK(aboutPalm.linear().isApprox(aboutCentre.linear()));
    // A translation is added as it is, whatever the pivot.
    const Offset t = correctiveOffset(Strategy::Translation, kPalm, kApproach, kFinger, {}, rng);
    CHECK((applyOffset(grasp, t, 1.0, centre).translation() - grasp.translation()).isApprox(t.translation));
}
