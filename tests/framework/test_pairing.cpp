// smx::Pairing (framework/include/smx/pairing.h) on plain data with a fake clock: the same pairs
// whatever comes first, in key order, bounded, and what had no partner said so.
#include <smx/pairing.h>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace {

using P = smx::Pairing<std::string, int>;

struct Event
{
    bool isA;
    int64_t key;
    int value; // B's value; A's is "a<key>"
};

// Feeds the events at the fake times given (one per event) and polls after each; then polls at `end`.
std::vector<P::Result> run(P& p, const std::vector<Event>& events, const std::vector<double>& times, double end)
{
    std::vector<P::Result> out;
    for (size_t i = 0; i < events.size(); ++i) {
        const Event& e = events[i];
        if (e.isA)
            p.addA(e.key, "a" + std::to_string(e.key), times[i]);
        else
            p.addB(e.key, e.value);
        for (auto& r : p.poll(times[i]))
            out.push_back(std::move(r));
    }
    for (auto& r : p.poll(end))
        out.push_back(std::move(r));
    return out;
}

std::vector<std::string> summary(const std::vector<P::Result>& rs)
{
    std::vector<std::string> s;
    for (const auto& r : rs)
        s.push_back(r.a + (r.b ? "+" + std::to_string(*r.b) : std::string(" alone ") + std::to_string(int(r.why))));
    return s;
}

std::vector<double> at(double t, size_t n)
{
    return std::vector<double>(n, t);
}

} // namespace

TEST_CASE("pairing: the same pairs in key order whether the partner comes first, last or a second later")
{
    const std::vector<Event> aFirst = {{true, 10, 0},  {false, 10, 1}, {true, 20, 0},
                                       {false, 20, 2}, {true, 30, 0},  {false, 30, 3}};
    const std::vector<Event> bFirst = {{false, 10, 1}, {false, 20, 2}, {false, 30, 3},
                                       {true, 10, 0},  {true, 20, 0},  {true, 30, 0}};
    const std::vector<Event> aLate = {{false, 10, 1}, {true, 10, 0}, {false, 20, 2},
                                      {false, 30, 3}, {true, 20, 0}, {true, 30, 0}};
    const std::vector<std::string> expected = {"a10+1", "a20+2", "a30+3"};
    P p1, p2, p3, p4;
    CHECK(summary(run(p1, aFirst, at(0, 6), 0)) == expected);
    CHECK(summary(run(p2, bFirst, at(0, 6), 0)) == expected);
    CHECK(summary(run(p3, aLate, {0, 0, 0, 0, 1, 1}, 1)) == expected);
    // The B's a second after their A's (the fake clock): nothing out until they come, then in order.
    p4.addA(10, "a10", 0);
    p4.addA(20, "a20", 0);
    CHECK(p4.poll(0.5).empty());
    p4.addB(10, 1);
    const auto first = p4.poll(1.0);
    REQUIRE(summary(first) == std::vector<std::string>{"a10+1"});
    CHECK(first[0].waited_s == Approx(1.0));
    p4.addB(20, 2);
    CHECK(summary(p4.poll(1.0)) == std::vector<std::string>{"a20+2"});
    CHECK(p4.waiting() == 0);
}

TEST_CASE("pairing: an A whose partner does not come within the timeout comes out alone, and the later ones go on")
{
    P p(P::Options{P::Match::Nearest, 0, 3.0, 64});
    p.addA(10, "a10", 0);
    p.addA(20, "a20", 1);
    CHECK(p.poll(2.9).empty());
    REQUIRE(p.oldestWaiting() == 10);
    const auto late = p.poll(3.0);
    REQUIRE(late.size() == 1);
    CHECK(late[0].why == P::Why::Timeout);
    CHECK_FALSE(late[0].b);
    CHECK(late[0].waited_s == Approx(3.0));
    CHECK(P::explain(late[0]) == "waited 3.0 s");
    p.addB(20, 2);
    const auto rs = p.poll(3.5);
    REQUIRE(rs.size() == 1);
    CHECK(rs[0].why == P::Why::Paired);
    CHECK(*rs[0].b == 2);
}

TEST_CASE("pairing: a later partner without one of the A's key decides it alone at once")
{
    P p;
    p.addA(10, "a10", 0);
    p.addB(11, 1);
    const auto rs = p.poll(0);
    REQUIRE(rs.size() == 1);
    CHECK(rs[0].why == P::Why::NoPartner);
}

TEST_CASE("pairing: with a tolerance the nearest partner within it, decided once one at or after the key came")
{
    P p(P::Options{P::Match::Nearest, 5, 3.0, 64});
    p.addB(96, 1);
    p.addA(100, "a100", 0);
    CHECK(p.poll(0).empty()); // 96 is within 5, but one nearer may still come
    p.addB(101, 2);
    const auto rs = p.poll(0);
    REQUIRE(rs.size() == 1);
    CHECK(*rs[0].b == 2);
    CHECK(rs[0].partner_key == 101);
}

TEST_CASE("pairing: at-or-before takes the newest partner keyed at or before the A, the same for reordered input")
{
    using Q = smx::Pairing<std::string, int>;
    const Q::Options o{Q::Match::AtOrBefore, 0, 3.0, 64};
    std::vector<std::string> firstRun, secondRun;
    {
        Q q(o);
        q.addB(5, 1);
        q.addA(10, "a10", 0);
        q.addB(15, 2);
        q.addA(20, "a20", 0);
        q.addB(20, 3);
        for (const auto& r : q.poll(0))
            firstRun.push_back(r.a + "+" + std::to_string(*r.b));
    }
    {
        Q q(o);
        q.addA(10, "a10", 0);
        q.addA(20, "a20", 0);
        CHECK(q.poll(1).empty());
        q.addB(5, 1);
        CHECK(q.poll(1).empty()); // nothing at or after 10 yet: a state between 5 and 10 may still come
        q.addB(15, 2);
        q.addB(20, 3);
        for (const auto& r : q.poll(1))
            secondRun.push_back(r.a + "+" + std::to_string(*r.b));
    }
    CHECK(firstRun == std::vector<std::string>{"a10+1", "a20+3"});
    CHECK(secondRun == firstRun);
}

TEST_CASE("pairing: bounded, the oldest A pushed out by newer ones says so and old partners are dropped")
{
    P p(P::Options{P::Match::Nearest, 0, 3.0, 2});
    p.addA(10, "a10", 0);
    p.addA(20, "a20", 0);
    p.addA(30, "a30", 0);
    const auto rs = p.poll(0);
    REQUIRE(rs.size() == 1);
    CHECK(rs[0].a == "a10");
    CHECK(rs[0].why == P::Why::Overflow);
    for (int k = 0; k < 10; ++k)
        p.addB(100 + k, k);
    CHECK(p.partners() == 2);
}

TEST_CASE("pairing: not waiting, or past the timeout with best_on_timeout, an A takes the best partner there is")
{
    using Q = smx::Pairing<std::string, int>;
    Q q(Q::Options{Q::Match::AtOrBefore, 0, 3.0, 64, true});
    q.addB(5, 1);
    q.addA(10, "a10", 0);
    CHECK(q.poll(1).empty());
    const auto late = q.poll(3);
    REQUIRE(late.size() == 1);
    CHECK(late[0].why == Q::Why::Timeout);
    CHECK(*late[0].b == 1);
    q.addA(20, "a20", 4);
    const auto now = q.poll(4, false);
    REQUIRE(now.size() == 1);
    CHECK(now[0].why == Q::Why::Paired);
    CHECK(*now[0].b == 1);
}
