// Section 3.3 (extraction) and appendix A (de-noising) of Aksoy, Tamosiunaite, Wörgötter on scene
// graphs and chains worked by hand in the comments.
#include <smx/sec/denoise.h>
#include <smx/sec/extract.h>

#include <catch2/catch.hpp>

using namespace smx::sec;

namespace {

SceneGraph graph(uint64_t frame, std::vector<uint32_t> segments, std::vector<std::pair<uint32_t, uint32_t>> touching)
{
    SceneGraph g;
    g.frame = frame;
    g.stamp = double(frame) / 30;
    g.segments = std::move(segments);
    g.touching = std::move(touching);
    return g;
}

using Pairs = std::vector<std::pair<uint32_t, uint32_t>>;

// In the spirit of Fig. A.13 (a hand 4 putting a cup 1 on a box 3; the figure's matrix is not in the
// text): the hand touches the box by accident (row 3-4) and, through occlusion, a spoon split into
// segments 6 and 7 (row 6-7) that the hand brushes (row 4-6).
//            key frame 0 1 2 3 4 5 6 7
//   3-4 (hand, box)    A N N T N N N A
//   1-4 (cup, hand)    A N T T T T N A
//   1-3 (cup, box)     N N N N T T T T
//   6-7 (spoon parts)  N N N T T N N N
//   4-6 (hand, spoon)  A N N N T N N A
Sec putting()
{
    return Sec::fromStrings({"ANNTNNNA", "ANTTTTNA", "NNNNTTTT", "NNNTTNNN", "ANNNTNNA"},
                            {{3, 4}, {1, 4}, {1, 3}, {6, 7}, {4, 6}});
}

} // namespace

TEST_CASE("section 3.3: a main graph wherever a node or an edge appears or disappears")
{
    // frame  segments  touching
    //   0    1 2       -          first graph: main graph
    //  10    1 2       -          no change
    //  20    1 2 3     -          node 3 appears: main graph
    //  30    1 2 3     1-3        edge formed: main graph
    //  40    1 2 3     1-3        no change
    //  50    1 2 3     -          edge deleted: main graph
    //  60    1 2       -          node 3 deleted: main graph
    const std::vector<SceneGraph> g = {graph(0, {1, 2}, {}),           graph(10, {2, 1}, {}),
                                       graph(20, {1, 2, 3}, {}),       graph(30, {1, 2, 3}, {{3, 1}}),
                                       graph(40, {3, 2, 1}, {{1, 3}}), graph(50, {1, 2, 3}, {}),
                                       graph(60, {1, 2}, {})};
    CHECK(mainGraphs(g) == std::vector<size_t>{0, 2, 3, 5, 6}); // unordered input compares normalized
    // Every pair of segments ever seen, a column per main graph:
    //   1-2: N N N N N   (never touching)
    //   1-3: A N T N A   (3 absent in the first and last main graph)
    //   2-3: A N N N A
    const Sec full = fullEventChain(g);
    CHECK(full.pairs == Pairs{{1, 2}, {1, 3}, {2, 3}});
    CHECK(full.toStrings() == std::vector<std::string>{"NNNNN", "ANTNA", "ANNNA"});
    CHECK(full.key_frames == std::vector<uint64_t>{0, 20, 30, 50, 60}); // the frames, not the indices
    // Only 1-3 changes between N and T.
    const Sec s = extractSec(g);
    CHECK(s.str() == "1-3: ANTNA\n");
    CHECK(s.key_frames == full.key_frames);
    CHECK_NOTHROW(s.check());
    CHECK(extractSec({}).rowCount() == 0);
    CHECK_THROWS_WITH(extractSec({graph(5, {1}, {{1, 2}})}), Catch::Contains("frame 5: touching pair 1-2"));
}

TEST_CASE("section 3.3: static rows (no change from N to T or back) are deleted")
{
    CHECK(hasTouchingChange({Relation::Absent, Relation::NotTouching, Relation::Touching, Relation::Absent}));
    CHECK(hasTouchingChange({Relation::Touching, Relation::Touching, Relation::NotTouching}));
    CHECK_FALSE(hasTouchingChange({Relation::NotTouching, Relation::NotTouching, Relation::NotTouching}));
    CHECK_FALSE(hasTouchingChange({Relation::Absent, Relation::NotTouching, Relation::Absent}));
    // Choice: an absence in between is no change from N to T (the pair was not seen in between).
    CHECK_FALSE(hasTouchingChange({Relation::NotTouching, Relation::Absent, Relation::Touching}));
    CHECK_FALSE(hasTouchingChange({Relation::Touching, Relation::Absent, Relation::NotTouching}));
    const Sec s =
        removeStaticRows(Sec::fromStrings({"NNNN", "NTTN", "NAAT", "AATT"}, {{1, 2}, {1, 3}, {2, 3}, {3, 4}}));
    CHECK(s.str() == "1-3: NTTN\n");
    CHECK(s.columnCount() == 4); // columns are not touched here (appendix A drops repeated ones)
}

TEST_CASE("appendix A: rows compared with eq. A.1 [A N T ... T N A]")
{
    // Compressed eq. A.1: AN NT TN NA.
    //   ANTTNA   -> AN NT TN NA: 100
    //   NNTTNN   -> NT TN: at shift 2 of the pattern 2 equal of 4 -> 50
    //   ANTA     -> AN NT TA: shift 1: AN, NT equal, TA/TN not -> 2/4 = 50
    //   NNNTTT   -> NT: best shift 2 -> 1/4 = 25
    CHECK(patternSimilarity(Sec::fromStrings({"ANTTNA"}).rows[0]) == 100);
    CHECK(patternSimilarity(Sec::fromStrings({"NNTTNN"}).rows[0]) == 50);
    CHECK(patternSimilarity(Sec::fromStrings({"ANTA"}).rows[0]) == 50);
    CHECK(patternSimilarity(Sec::fromStrings({"NNNTTT"}).rows[0]) == 25);
    // The most similar row wins even with fewer touches: NTTTTN (50, four T) vs ANTNNA (100, one T).
    CHECK(manipulatorRow(Sec::fromStrings({"NTTTTN", "ANTNNA"})) == size_t(1));
    // Equally similar rows: the one with more touching relations (Fig. A.13: "the second row has a higher
    // probability ... due to having more touching relations"): rows 0 and 1 are both 100, row 1 has four T.
    CHECK(manipulatorRow(putting()) == size_t(1));
    // Then the first row.
    CHECK(manipulatorRow(Sec::fromStrings({"ANTNA", "ANTNA"})) == size_t(0));
    CHECK_FALSE(manipulatorRow(Sec{}).has_value());
}

TEST_CASE("appendix A, rule 5: of the chosen pair the manipulator appears later")
{
    const Sec s = putting();
    // Segment 1 (cup) is not absent in row 1-3 at key frame 0; segment 4 (hand) is first seen at 1.
    CHECK(presence(s, 1) == std::vector<bool>{true, true, true, true, true, true, true, true});
    CHECK(presence(s, 4) == std::vector<bool>{false, true, true, true, true, true, true, false});
    const Roles r = rolesOfRow(s, 1);
    CHECK(r.manipulator == 4);
    CHECK(r.primary_object == 1);
    // Choice, both appear together: the one leaving earlier is the manipulator. 5 leaves at column 3,
    // 2 stays (row 2-8 keeps it present).
    const Sec t = Sec::fromStrings({"NTNA", "NTNN"}, {{2, 5}, {2, 8}});
    CHECK(rolesOfRow(t, 0).manipulator == 5);
    CHECK(rolesOfRow(t, 0).primary_object == 2);
    CHECK_THROWS(rolesOfRow(t, 2));
}

TEST_CASE("appendix A, rule 2: rows of the manipulator touching other objects are removed")
{
    const Roles r{4, 1};
    // 3-4 and 4-6 pair the hand with other objects and hold a T: removed. 1-4, 1-3, 6-7 stay. A row of
    // the hand with another object without any T (here 4-9) is not touching and stays.
    Sec s = putting();
    s.pairs.push_back({4, 9});
    s.rows.push_back(Sec::fromStrings({"ANNNNNNA"}).rows[0]);
    const Sec out = removeManipulatorTouchingOthers(s, r);
    CHECK(out.pairs == Pairs{{1, 4}, {1, 3}, {6, 7}, {4, 9}});
    CHECK(out.columnCount() == 8);
}

TEST_CASE("appendix A, rule 3: segments not interacting with manipulator or primary object are removed")
{
    const Roles r{4, 1};
    // After rule 2: 1-4, 1-3, 6-7. The box 3 touches the cup: secondary. 6 and 7 touch neither the hand
    // nor the cup: row 6-7 removed (the spoon of Fig. A.13).
    std::vector<uint32_t> secondary;
    const Sec out = removeNonInteractingSegments(removeManipulatorTouchingOthers(putting(), r), r, &secondary);
    CHECK(out.pairs == Pairs{{1, 4}, {1, 3}});
    CHECK(secondary == std::vector<uint32_t>{3});
    // Choice: interaction is judged after rule 2. Add 3-6 (the spoon touching the box): 6 touches the
    // hand only by accident (4-6, removed by rule 2), so 6 is no secondary object; it touches the box, a
    // secondary object, so it is a supporter (section 4.2, the hand holding the cucumber) and 3-6 stays;
    // 7 touches only 6, two steps away: 6-7 goes.
    Sec s = putting();
    s.pairs.push_back({3, 6});
    s.rows.push_back(Sec::fromStrings({"NNNNNTTN"}).rows[0]);
    std::vector<uint32_t> after_secondary, after_supporters;
    const Sec after =
        removeNonInteractingSegments(removeManipulatorTouchingOthers(s, r), r, &after_secondary, &after_supporters);
    CHECK(after.pairs == Pairs{{1, 4}, {1, 3}, {3, 6}});
    CHECK(after_secondary == std::vector<uint32_t>{3});
    CHECK(after_supporters == std::vector<uint32_t>{6});
    // Judged on the raw chain, 6 would be secondary (via 4-6), 7 a supporter (via 6-7): every row stays.
    std::vector<uint32_t> raw_secondary, raw_supporters;
    const Sec raw = removeNonInteractingSegments(s, r, &raw_secondary, &raw_supporters);
    CHECK(raw_secondary == std::vector<uint32_t>{3, 6});
    CHECK(raw_supporters == std::vector<uint32_t>{7});
    CHECK(raw.pairs == Pairs{{3, 4}, {1, 4}, {1, 3}, {6, 7}, {4, 6}, {3, 6}});
    const DenoiseResult d = denoise(s);
    CHECK(d.sec.pairs == Pairs{{1, 4}, {1, 3}, {3, 6}});
    CHECK(d.supporters == std::vector<uint32_t>{6});
    // A row between two secondary objects stays: 3 and 5 both touch the cup.
    const Sec two = Sec::fromStrings({"ANTNA", "NTTNN", "NNTNN", "TNNTT"}, {{1, 4}, {1, 3}, {1, 5}, {3, 5}});
    CHECK(removeNonInteractingSegments(two, r).rowCount() == 4);
}

TEST_CASE("appendix A: repeated columns are dropped, the first key frame of a run kept")
{
    // Columns of 1-4 / 1-3 after rules 2 and 3:
    //   0 (A,N)  1 (N,N)  2 (T,N)  3 (T,N) = 2  4 (T,T)  5 (T,T) = 4  6 (N,T)  7 (A,T)
    // -> 3 and 5 dropped: ANTTNA / NNNTTT at key frames 0 1 2 4 6 7.
    const Sec s = Sec::fromStrings({"ANTTTTNA", "NNNNTTTT"}, {{1, 4}, {1, 3}});
    const Sec out = dropRepeatedColumns(s);
    CHECK(out.toStrings() == std::vector<std::string>{"ANTTNA", "NNNTTT"});
    CHECK(out.key_frames == std::vector<uint64_t>{0, 1, 2, 4, 6, 7});
    // Choice: only consecutive repeats; N T N T keeps its four columns.
    CHECK(dropRepeatedColumns(Sec::fromStrings({"NTNT"})).columnCount() == 4);
    CHECK(dropRepeatedColumns(Sec::fromStrings({"NNNN"})).columnCount() == 1);
}

TEST_CASE("appendix A: the whole de-noising of the Fig. A.13-like putting chain")
{
    // Rows 3-4 (rule 2), 4-6 (rule 2) and 6-7 (rule 3) removed, then the repeated columns 3 and 5.
    const DenoiseResult d = denoise(putting());
    REQUIRE(d.roles.has_value());
    CHECK(d.roles->manipulator == 4);
    CHECK(d.roles->primary_object == 1);
    CHECK(d.secondary_objects == std::vector<uint32_t>{3});
    CHECK(d.sec.str() == "1-4: ANTTNA\n1-3: NNNTTT\n");
    CHECK(d.sec.key_frames == std::vector<uint64_t>{0, 1, 2, 4, 6, 7});
    // Extraction then de-noising from scene graphs: the hand 4 comes, touches the cup 1, leaves; a
    // bystander pair 8-9 touches once and never meets hand or cup.
    const std::vector<SceneGraph> g = {graph(0, {1, 8, 9}, {}),          graph(1, {1, 4, 8, 9}, {}),
                                       graph(2, {1, 4, 8, 9}, {{1, 4}}), graph(3, {1, 4, 8, 9}, {{1, 4}, {8, 9}}),
                                       graph(4, {1, 4, 8, 9}, {{1, 4}}), graph(5, {1, 4, 8, 9}, {}),
                                       graph(6, {1, 8, 9}, {})};
    // Raw: 1-4 ANTTTNA, 8-9 NNNTNNN (1-8, 1-9, 4-8, 4-9 static); de-noised: 8-9 gone, column 3 (T) =
    // column 2 and 4 -> 1-4: ANTNA at frames 0 1 2 5 6.
    const Sec raw = extractSec(g);
    CHECK(raw.str() == "1-4: ANTTTNA\n8-9: NNNTNNN\n");
    // The rows left cannot tell who came later: 1 is only in 1-4 (1-8, 1-9 were static), A where 4 is.
    // Without the graphs' segments the tie falls to the pair's first segment; with them 4 (absent at
    // key frame 0) is the manipulator.
    CHECK(presence(raw, 1) == presence(raw, 4));
    CHECK(denoise(raw).roles->manipulator == 1);
    const KeyFrameSegments segments = keyFrameSegments(g);
    CHECK(segments.front() == std::vector<uint32_t>{1, 8, 9});
    const DenoiseResult e = denoise(raw, &segments);
    CHECK(e.sec.str() == "1-4: ANTNA\n");
    CHECK(e.sec.key_frames == std::vector<uint64_t>{0, 1, 2, 5, 6});
    CHECK(e.roles->manipulator == 4);
    CHECK(e.roles->primary_object == 1);
    const KeyFrameSegments too_few(3);
    CHECK_THROWS_WITH(denoise(raw, &too_few), Catch::Contains("3 key frames of segments for 7 columns"));
    // Nothing to de-noise.
    CHECK_FALSE(denoise(Sec{}).roles.has_value());
}
