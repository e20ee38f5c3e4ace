// Sample validation (smx/msg/validate.h) on plain messages: each rule's kind and the field it names.
#include <catch2/catch.hpp>

#include <smx/msg/registry.h>
#include <smx/msg/validate.h>

#include <cmath>
#include <limits>

using namespace smx::msg;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

PointCloud cloud(uint32_t w, uint32_t h)
{
    PointCloud c;
    c.width(w), c.height(h);
    c.xyz().assign(3 * size_t(w) * h, 0.5f);
    c.rgb().assign(3 * size_t(w) * h, 7);
    return c;
}

void requireProblem(const Problem& p, const std::string& kind, const std::string& detailPart)
{
    INFO("kind '" << p.kind << "', detail '" << p.detail << "'");
    REQUIRE(p.kind == kind);
    CHECK(p.detail.find(detailPart) != std::string::npos);
}

}  // namespace

TEST_CASE("validate: a cloud's sizes against width × height, infinity but not NaN rejected", "[validate]")
{
    PointCloud c = cloud(4, 3);
    CHECK(validate(c).ok());
    c.xyz()[5] = kNaN;  // an invalid pixel of an organized cloud
    CHECK(validate(c).ok());

    PointCloud shortXyz = cloud(4, 3);
    shortXyz.xyz().resize(30);
    requireProblem(validate(shortXyz), "xyz size", "xyz holds 30 entries, 3 × width × height = 3 × 4 × 3 = 36");

    PointCloud shortRgb = cloud(4, 3);
    shortRgb.rgb().pop_back();
    requireProblem(validate(shortRgb), "rgb size", "rgb holds 35 entries");

    PointCloud inf = cloud(4, 3);
    inf.xyz()[7] = -kInf;
    requireProblem(validate(inf), "infinite xyz", "point 2 has y = -inf");

    PointCloud huge;  // sizes that would overflow 32 bits, no data
    huge.width(1u << 20), huge.height(1u << 20);
    requireProblem(validate(huge), "points count", "over the limit 16777216");

    PointCloud empty;
    CHECK(validate(empty).ok());
}

TEST_CASE("validate: labeled clouds need one label per point", "[validate]")
{
    LabeledPointCloud l;
    l.width(2), l.height(2);
    l.xyz().assign(12, 0.f), l.rgb().assign(12, 0), l.labels().assign(4, 1);
    CHECK(validate(l).ok());
    l.labels().resize(3);
    requireProblem(validate(l), "labels size", "labels holds 3 entries, width × height = 2 × 2 = 4");
}

TEST_CASE("validate: images by encoding, step and data size", "[validate]")
{
    Image im;
    im.width(4), im.height(2), im.encoding("rgb8"), im.step(12);
    im.data().assign(24, 0);
    CHECK(validate(im).ok());
    Image padded = im;
    padded.step(16), padded.data().assign(32, 0);
    CHECK(validate(padded).ok());

    Image e = im;
    e.encoding("yuv422");
    requireProblem(validate(e), "encoding", "'yuv422' is not one of");
    Image s = im;
    s.step(11);
    requireProblem(validate(s), "step", "step is 11 bytes, less than width × 3 bytes = 12");
    Image d = im;
    d.data().resize(23);
    requireProblem(validate(d), "data size", "data holds 23 entries, step × height = 12 × 2 = 24");
    Image big = im;
    big.width(40000);
    requireProblem(validate(big), "image side", "40000 × 2 px");
    CHECK(bytesPerPixel("32FC1") == 4);
    CHECK(bytesPerPixel("mono16") == 2);
}

TEST_CASE("validate: non-finite numbers in poses, commands and hypotheses, with the field's path", "[validate]")
{
    PushCommand push;
    push.direction().x(1);
    push.distance(0.05), push.speed(0.02);
    CHECK(validate(push).ok());
    push.distance(std::nan(""));
    requireProblem(validate(push), "non-finite distance", "distance = nan");

    HandPose hand;
    hand.palm().orientation().w(1);
    hand.fingertips().resize(5);
    CHECK(validate(hand).ok());
    hand.fingertips()[3].y(kInf);
    requireProblem(validate(hand), "non-finite fingertips[]", "fingertips[3] = (0, inf, 0)");
    hand.fingertips().resize(40);
    requireProblem(validate(hand), "fingertips count", "fingertips holds 40 entries, over the limit 16");

    ObjectHypotheses hs;
    hs.hypotheses().resize(3);
    for (auto& h : hs.hypotheses()) h.confidence(0.5f);
    CHECK(validate(hs).ok());
    hs.hypotheses()[2].centroid().z(std::nan(""));
    requireProblem(validate(hs), "non-finite hypotheses[].centroid", "hypotheses[2].centroid = (0, 0, nan)");
    hs.hypotheses()[2].centroid().z(0);
    hs.hypotheses()[1].confidence(1.5f);
    requireProblem(validate(hs), "hypotheses[].confidence range", "hypotheses[1].confidence = 1.5, outside 0..1");

    VerifiedObject v;
    v.motion().orientation().x(kInf);
    requireProblem(validate(v), "non-finite motion", "motion.orientation = (inf, 0, 0, 0)");

    GraspCommand g;
    g.grasp().position().x(kNaN);
    requireProblem(validate(g), "non-finite grasp.position", "grasp.position = (nan, 0, 0)");
}

TEST_CASE("validate: paired lists and SEC matrices", "[validate]")
{
    SegmentGraph graph;
    graph.edge_a({1, 2}), graph.edge_b({2});
    requireProblem(validate(graph), "edge_b size", "edge_b holds 1 entries, the size of edge_a = 2");

    SceneGraph scene;
    scene.touch_a({1}), scene.touch_b({});
    requireProblem(validate(scene), "touch_b size", "touch_b holds 0 entries, the size of touch_a = 1");

    SecMatrix sec;
    sec.rows(2), sec.cols(3), sec.segment_a({1, 1}), sec.segment_b({2, 3}), sec.key_frames({0, 4, 9});
    sec.relations({'N', 'T', 'A', 'A', 'N', 'T'});
    CHECK(validate(sec).ok());
    SecMatrix badValue = sec;
    badValue.relations()[4] = 'X';
    requireProblem(validate(badValue), "relations value", "relations[4] (row 1, column 1) is 88, not 'A', 'N' or 'T'");
    SecMatrix shortRelations = sec;
    shortRelations.relations().pop_back();
    requireProblem(validate(shortRelations), "relations size", "rows × cols = 2 × 3 = 6");
    SecMatrix rows = sec;
    rows.segment_b({2});
    requireProblem(validate(rows), "segment_b size", "segment_b holds 1 entries, rows = 2");

    EdgeCloud edges;
    edges.confidences({0.5f, 0.7f}), edges.xyz(std::vector<float>(6, 0.f)), edges.directions(std::vector<float>(5, 0.f));
    requireProblem(validate(edges), "directions size", "directions holds 5 entries, 3 × the size of confidences = 3 × 2 = 6");
    edges.directions(std::vector<float>(6, 0.f));
    CHECK(validate(edges).ok());
    edges.xyz()[4] = kNaN;  // edges are measured points: NaN is not one
    requireProblem(validate(edges), "non-finite xyz", "xyz[4] = nan");

    ObjectRecognition r;
    r.ranked_ids({3, 4}), r.ranked_votes({60});
    requireProblem(validate(r), "ranked_votes size", "ranked_votes holds 1 entries, the size of ranked_ids = 2");
}

TEST_CASE("validate: headers with over-long names", "[validate]")
{
    Payload p;
    CHECK(validate(p).ok());
    p.header().source(std::string(5000, 'x'));
    requireProblem(validate(p), "header.source count", "header.source holds 5000 entries, over the limit 4096");
}

TEST_CASE("validate: every registered type validates, a default sample is valid (an Image needs its encoding)",
          "[validate]")
{
    for (const MessageType* t : allTypes()) {
        INFO(t->name);
        REQUIRE(t->validate != nullptr);
        void* sample = t->create();
        const Problem p = t->validate(sample);
        if (t->name == "smx::msg::Image") {
            CHECK(p.kind == "encoding");
        } else {
            CHECK(p.ok());
        }
        t->destroy(sample);
    }
}
