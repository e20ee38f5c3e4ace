// A whole verification session on synthetic scenes: the defined outcome of each kind of push.
#include "scene.h"

#include <smx/push_verifier/session.h>

#include <catch2/catch.hpp>

using namespace smx::push_verifier;
using namespace smx::push_verifier::testing;

namespace {

std::vector<Box> texturedBox(int x, int y)
{
    return {{x, y, x + 6, y + 12, 0.06f, 200, 40, 40}, {x + 6, y, x + 12, y + 12, 0.06f, 40, 40, 200}};
}

// Segment labels: 1 for the pixels of the first box, 2 for the second, 0 elsewhere.
std::vector<uint32_t> labelsOf(const RgbdCloud& c, const std::vector<std::pair<int, int>>& corners)
{
    std::vector<uint32_t> labels(c.size(), 0);
    for (size_t k = 0; k < corners.size(); ++k)
        for (int y = corners[k].second; y < corners[k].second + 12; ++y)
            for (int x = corners[k].first; x < corners[k].first + 12; ++x) labels[size_t(y) * c.width + x] = uint32_t(k + 1);
    return labels;
}

SessionParams params()
{
    SessionParams p;
    p.minSegmentPoints = 50;
    p.maxAttempts = 2;
    return p;
}

}  // namespace

TEST_CASE("session: the table plane gives up and the push target, the box is pushed toward the centre")
{
    const RgbdCloud c = tableScene(100, 60, texturedBox(20, 24));
    VerificationSession s(params());
    auto plan = s.start(c, labelsOf(c, {{20, 24}}));
    REQUIRE(plan);
    CHECK(s.table().up.z() == Approx(-1.0f).margin(0.01f));
    CHECK(s.table().centre.z() == Approx(1.0f).margin(0.01f));
    CHECK(plan->direction.x() > 0.9f);
    CHECK(s.hypotheses().size() == 1);
}

TEST_CASE("session: a push that moves nothing is reported, the next hypothesis is tried, then it gives up")
{
    const RgbdCloud c = tableScene(100, 60, [] {
        auto a = texturedBox(10, 24), b = texturedBox(60, 24);
        a.insert(a.end(), b.begin(), b.end());
        return a;
    }());
    VerificationSession s(params());
    auto first = s.start(c, labelsOf(c, {{10, 24}, {60, 24}}));
    REQUIRE(first);
    std::optional<PushPlan> next;
    StepReport r = s.afterPush(c, next);
    CHECK_FALSE(r.moved);
    CHECK(r.reason == std::string("nothing changed"));
    REQUIRE(next);  // the other box
    CHECK(next->contact.x() * first->contact.x() < 0);
    r = s.afterPush(c, next);
    CHECK_FALSE(r.moved);
    CHECK_FALSE(next);
    CHECK(s.done());
    CHECK(s.pushes() == 2);
    CHECK(s.verifiedPushes() == 0);
}

TEST_CASE("session: a pushed box is verified and followed for three pushes")
{
    VerificationSession s(params());
    const RgbdCloud c0 = tableScene(120, 60, texturedBox(10, 24));
    REQUIRE(s.start(c0, labelsOf(c0, {{10, 24}})));
    std::optional<PushPlan> next;
    for (int push = 1; push <= 3; ++push) {
        const RgbdCloud c = tableScene(120, 60, texturedBox(10 + 15 * push, 24));
        const StepReport r = s.afterPush(c, next);
        INFO("push " << push << ": " << r.reason);
        CHECK(r.verified);
        CHECK(r.verifiedPoints > 50);
        REQUIRE(s.tracked());
    }
    CHECK_FALSE(next);
    CHECK(s.done());
    CHECK(s.verifiedPushes() == 3);
}

TEST_CASE("session: two boxes moving together end up in one followed hypothesis or one of them, never a crash")
{
    VerificationSession s(params());
    auto both = [](int x) {
        auto a = texturedBox(x, 18), b = texturedBox(x, 31);
        a.insert(a.end(), b.begin(), b.end());
        return a;
    };
    const RgbdCloud c0 = tableScene(120, 60, both(10));
    REQUIRE(s.start(c0, labelsOf(c0, {{10, 18}, {10, 31}})));
    std::optional<PushPlan> next;
    const StepReport r = s.afterPush(tableScene(120, 60, both(25)), next);
    CHECK(r.moved);
    CHECK(r.verified);
    REQUIRE(s.tracked());
    CHECK(s.tracked()->points.size() >= 100);
}

TEST_CASE("session: an object pushed out of view is not verified, the session ends in a defined state")
{
    VerificationSession s(params());
    const RgbdCloud c0 = tableScene(100, 60, texturedBox(80, 24));
    REQUIRE(s.start(c0, labelsOf(c0, {{80, 24}})));
    std::optional<PushPlan> next;
    const StepReport r = s.afterPush(tableScene(100, 60, {}), next);  // gone
    CHECK(r.moved);
    CHECK_FALSE(r.verified);
    CHECK(std::string(r.reason).size() > 0);
    CHECK_FALSE(s.tracked());
}

TEST_CASE("session: empty and all-NaN clouds give no push and no crash")
{
    VerificationSession s(params());
    CHECK_FALSE(s.start(RgbdCloud{}, {}));
    CHECK(s.done());
    RgbdCloud nan = tableScene(20, 20, {});
    std::fill(nan.xyz.begin(), nan.xyz.end(), std::numeric_limits<float>::quiet_NaN());
    VerificationSession s2(params());
    CHECK_FALSE(s2.start(nan, std::vector<uint32_t>(400, 1)));
}
