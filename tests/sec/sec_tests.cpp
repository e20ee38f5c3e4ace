#include <smx/sec/sec.h>

#include <catch2/catch.hpp>

using namespace smx::sec;

TEST_CASE("SEC from strings and back, bad rows and relations are named")
{
    const Sec s = Sec::fromStrings({"NNTTN", "AANTT"}, {{3, 9}, {6, 9}});
    CHECK(s.rowCount() == 2);
    CHECK(s.columnCount() == 5);
    CHECK(s.rows[0][2] == Relation::Touching);
    CHECK(s.rows[1][0] == Relation::Absent);
    CHECK(s.toStrings() == std::vector<std::string>{"NNTTN", "AANTT"});
    CHECK(s.str() == "3-9: NNTTN\n6-9: AANTT\n");
    CHECK_NOTHROW(s.check());
    CHECK_THROWS_WITH(Sec::fromStrings({"NNT", "NX"}), Catch::Contains("row 1 'NX'"));
    CHECK_THROWS_WITH(Sec::fromStrings({"NNT", "NXT"}), Catch::Contains("row 1 column 1: relation 'X'"));
    Sec bad = s;
    bad.rows[1].pop_back();
    CHECK_THROWS_WITH(bad.check(), Catch::Contains("row 1: 4 relations for 5 key frames"));
}

TEST_CASE("scene graph: normalized pairs, and pairs naming absent segments are refused")
{
    SceneGraph g;
    g.frame = 12;
    g.segments = {9, 3, 6, 3};
    g.touching = {{9, 3}, {3, 9}, {6, 9}};
    g.normalize();
    CHECK(g.segments == std::vector<uint32_t>{3, 6, 9});
    CHECK(g.touching == std::vector<std::pair<uint32_t, uint32_t>>{{3, 9}, {6, 9}});
    CHECK(g.touches(9, 6));
    CHECK_FALSE(g.touches(3, 6));
    SceneGraph h = g;
    h.touching.push_back({3, 4});
    CHECK_THROWS_WITH(h.normalize(), Catch::Contains("frame 12: touching pair 3-4 names segment 4"));
    h.touching = {{6, 6}};
    CHECK_THROWS_WITH(h.normalize(), Catch::Contains("segment 6 touches itself"));
}
