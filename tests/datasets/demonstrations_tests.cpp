// The demonstration generator: counts, determinism, the relation scripts of
// datasets/DEMONSTRATIONS.md, the variations and the noise model; and smx_sec's decomposition of the
// chained sequences back into their parts.
#include <smx/datasets/demonstrations.h>
#include <smx/sec/decompose.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>

using namespace smx::sec;
using namespace smx::datasets;

namespace {

GeneratorParams noiseFree()
{
    GeneratorParams p;
    p.noise_level = 0;
    return p;
}

char relationIn(const SceneGraph& g, uint32_t a, uint32_t b)
{
    if (!g.has(a) || !g.has(b)) return 'A';
    return g.touches(a, b) ? 'T' : 'N';
}

// The relation of a pair over the frames with repeats collapsed ("ANTNA").
std::string row(const std::vector<SceneGraph>& frames, uint32_t a, uint32_t b)
{
    std::string out;
    for (const SceneGraph& g : frames) {
        const char r = relationIn(g, a, b);
        if (out.empty() || out.back() != r) out += r;
    }
    return out;
}

// The sequence of distinct graphs with segments replaced by role labels (role + index in the role).
std::vector<std::string> roleGraphs(const Demonstration& d)
{
    std::map<uint32_t, std::string> label;
    std::map<SegmentRole, int> counts;
    for (const SegmentInfo& s : d.segments)
        label[s.id] = segmentRoleName(s.role) + std::to_string(counts[s.role]++);
    std::vector<std::string> out;
    for (const SceneGraph& g : d.frames) {
        std::set<std::string> present;
        for (uint32_t id : g.segments)
            present.insert(label[id]);
        std::string s;
        for (const auto& l : present)
            s += l + " ";
        std::set<std::string> pairs;
        for (const auto& p : g.touching)
            pairs.insert(std::min(label[p.first], label[p.second]) + "-" + std::max(label[p.first], label[p.second]));
        s += "|";
        for (const auto& p : pairs)
            s += " " + p;
        if (out.empty() || out.back() != s) out.push_back(s);
    }
    return out;
}

uint64_t touchFrames(const std::vector<SceneGraph>& frames, uint32_t a, uint32_t b)
{
    return uint64_t(std::count_if(frames.begin(), frames.end(), [&](const SceneGraph& g) { return g.touches(a, b); }));
}

bool sameFrames(const std::vector<SceneGraph>& x, const std::vector<SceneGraph>& y)
{
    if (x.size() != y.size()) return false;
    for (size_t i = 0; i < x.size(); ++i)
        if (x[i].frame != y[i].frame || x[i].stamp != y[i].stamp || x[i].segments != y[i].segments ||
            x[i].touching != y[i].touching)
            return false;
    return true;
}

// Flickers seen in `noisy` against the noise-free `clean`: a pair touching in clean frames f-1, f, f+1,
// both segments present in noisy frame f but not touching there.
int countFlickers(const std::vector<SceneGraph>& clean, const std::vector<SceneGraph>& noisy)
{
    int n = 0;
    for (size_t f = 1; f + 1 < clean.size(); ++f)
        for (const auto& p : clean[f].touching)
            if (clean[f - 1].touches(p.first, p.second) && clean[f + 1].touches(p.first, p.second) &&
                noisy[f].has(p.first) && noisy[f].has(p.second) && !noisy[f].touches(p.first, p.second))
                ++n;
    return n;
}

// Key frames (the first frame and every frame whose graph differs from the one before) at which a and b
// touch: the T entries of their row in the raw SEC.
int touchingKeyFrames(const std::vector<SceneGraph>& frames, uint32_t a, uint32_t b)
{
    int n = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
        const bool key =
            f == 0 || frames[f].segments != frames[f - 1].segments || frames[f].touching != frames[f - 1].touching;
        n += key && frames[f].touches(a, b);
    }
    return n;
}

int frameIndexOfLast(const std::vector<SceneGraph>& frames, uint32_t id)
{
    for (size_t f = frames.size(); f-- > 0;)
        if (frames[f].has(id)) return int(f);
    return -1;
}

} // namespace

TEST_CASE("demonstrations: names convert both ways, unknown names and bad actors are refused")
{
    for (int i = 0; i <= int(Manipulation::Pouring); ++i)
        CHECK(manipulationFromName(manipulationName(Manipulation(i))) == Manipulation(i));
    CHECK(manipulationName(Manipulation::Uncovering) == "uncovering");
    CHECK_THROWS_WITH(manipulationFromName("Cutting"), Catch::Contains("manipulation 'Cutting'"));
    CHECK(trainingManipulations().size() == 8);
    CHECK(std::find(trainingManipulations().begin(), trainingManipulations().end(), Manipulation::Pouring) ==
          trainingManipulations().end());
    CHECK_THROWS_WITH(generate(Manipulation::Pushing, 5, 0, GeneratorParams{}), Catch::Contains("actor 5"));
    CHECK_THROWS_WITH(generate(Manipulation::Pushing, 0, -1, GeneratorParams{}), Catch::Contains("version -1"));
}

TEST_CASE("demonstrations: 120 training samples, 15 pouring, 20 chains with 103 manipulations")
{
    const GeneratorParams p;
    const auto training = trainingSet(3, p);
    REQUIRE(training.size() == 120);
    std::map<std::pair<Manipulation, int>, int> per_actor;
    for (const auto& d : training)
        ++per_actor[{d.kind, d.actor}];
    CHECK(per_actor.size() == 40); // 8 manipulations x 5 actors
    for (const auto& [key, n] : per_actor)
        CHECK(n == 3);
    const auto pouring = pouringSet(3, p);
    CHECK(pouring.size() == 15);
    CHECK(std::all_of(pouring.begin(), pouring.end(),
                      [](const Demonstration& d) { return d.kind == Manipulation::Pouring; }));
    const auto chains = chainedSet(3, p);
    REQUIRE(chains.size() == 20);
    size_t parts = 0, pourings = 0;
    for (const auto& c : chains) {
        parts += c.parts.size();
        for (const auto& part : c.parts)
            pourings += part.first == Manipulation::Pouring;
    }
    CHECK(parts == 103);
    CHECK(pourings > 0);
}

TEST_CASE("demonstrations: the same seed gives the same recordings, another seed others")
{
    const GeneratorParams p;
    const auto a = trainingSet(11, p), b = trainingSet(11, p), c = trainingSet(12, p);
    REQUIRE(a.size() == b.size());
    int differing = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        CHECK(sameFrames(a[i].frames, b[i].frames));
        CHECK(a[i].manipulator == b[i].manipulator);
        differing += !sameFrames(a[i].frames, c[i].frames);
    }
    CHECK(differing == int(a.size()));
    const auto ca = chainedSet(11, p), cb = chainedSet(11, p);
    for (size_t i = 0; i < ca.size(); ++i) {
        CHECK(sameFrames(ca[i].frames, cb[i].frames));
        CHECK(ca[i].parts == cb[i].parts);
    }
}

TEST_CASE("demonstrations: every frame is a normalized graph with 30 Hz stamps, at noise levels 0, 1 and 2")
{
    for (double level : {0.0, 1.0, 2.0}) {
        GeneratorParams p;
        p.noise_level = level;
        auto all = trainingSet(5, p);
        for (auto& d : pouringSet(5, p))
            all.push_back(std::move(d));
        std::vector<std::vector<SceneGraph>> recordings;
        for (const auto& d : all)
            recordings.push_back(d.frames);
        for (const auto& c : chainedSet(5, p))
            recordings.push_back(c.frames);
        int bad = 0;
        for (const auto& frames : recordings) {
            CHECK(frames.size() > 60);
            for (size_t f = 0; f < frames.size(); ++f) {
                SceneGraph g = frames[f];
                try {
                    g.normalize();
                } catch (const std::invalid_argument&) {
                    ++bad;
                }
                if (g.segments != frames[f].segments || g.touching != frames[f].touching || frames[f].frame != f ||
                    std::abs(frames[f].stamp - double(f) / 30.0) > 1e-9)
                    ++bad;
            }
        }
        INFO("noise level " << level);
        CHECK(bad == 0);
    }
}

TEST_CASE("demonstrations: without noise each manipulation follows its documented relation script")
{
    // DEMONSTRATIONS.md, "Relation scripts": the noise-free rows with repeats collapsed.
    const GeneratorParams p = noiseFree();
    auto all = trainingSet(21, p);
    for (auto& d : pouringSet(21, p))
        all.push_back(std::move(d));
    for (const Demonstration& d : all) {
        INFO(manipulationName(d.kind) << " actor " << d.actor << " version " << d.version);
        const auto& f = d.frames;
        CHECK(row(f, d.manipulator, d.primary) == "ANTNA"); // eq. A.1
        const auto& s = d.secondary;
        switch (d.kind) {
        case Manipulation::Pushing:
            CHECK(s.empty());
            break;
        case Manipulation::Putting:
            REQUIRE(!s.empty());
            CHECK(row(f, d.primary, s[0]) == "NT");
            break;
        case Manipulation::Taking:
            REQUIRE(!s.empty());
            CHECK(row(f, d.primary, s[0]) == "TN");
            break;
        case Manipulation::Hiding:
            REQUIRE(!s.empty());
            for (uint32_t o : s)
                CHECK(row(f, d.primary, o) == "NTA");
            break;
        case Manipulation::Uncovering:
            REQUIRE(!s.empty());
            for (uint32_t o : s)
                CHECK(row(f, d.primary, o) == "ATN");
            break;
        case Manipulation::Stirring:
            REQUIRE(s.size() == 2);
            CHECK(row(f, d.primary, s[0]) == "NTN");   // spoon - liquid
            CHECK(row(f, d.primary, s[1]) == "NTNTN"); // spoon - cup wall
            CHECK(row(f, s[0], s[1]) == "T");          // liquid in the cup
            if (d.supporter != 0) CHECK(row(f, d.supporter, s[1]) == "ANTNA");
            break;
        case Manipulation::Cutting:
        case Manipulation::Chopping:
            REQUIRE(s.size() == 2);
            CHECK(row(f, d.primary, s[0]) == "NTN"); // knife - whole
            CHECK(row(f, d.primary, s[1]) == "ATN"); // knife - piece cut off
            CHECK(row(f, d.supporter, s[0]) == "ANTNA");
            break;
        case Manipulation::Pouring:
            REQUIRE(s.size() == 2);
            CHECK(row(f, d.primary, s[1]) == "ATNA"); // cup - stream
            CHECK(row(f, s[1], s[0]) == "ANTA");      // stream - target
            CHECK(row(f, d.primary, s[0]) == "N");
            break;
        }
        // Appendix A picks the manipulator by touching frequency: the supporter's row holds fewer T.
        if (d.supporter != 0) {
            const uint32_t held = d.kind == Manipulation::Stirring ? s[1] : s[0]; // the cup, the food
            CHECK(touchingKeyFrames(f, d.manipulator, d.primary) > touchingKeyFrames(f, d.supporter, held));
        }
        // Only the manipulator, the primary object, the supporter, the secondary objects touch.
        for (const SceneGraph& g : f)
            for (const auto& q : g.touching) {
                CHECK(q.first != q.second);
                CHECK((g.has(q.first) && g.has(q.second)));
            }
    }
}

TEST_CASE("demonstrations: cutting and chopping have the same relations, with a different timing and trajectory")
{
    const GeneratorParams p = noiseFree();
    for (int a = 0; a < 5; ++a)
        for (int v = 0; v < 3; ++v) {
            INFO("actor " << a << " version " << v);
            const Demonstration cut = generate(Manipulation::Cutting, a, v, p);
            const Demonstration chop = generate(Manipulation::Chopping, a, v, p);
            CHECK(roleGraphs(cut) == roleGraphs(chop));
            CHECK(roleGraphs(cut).size() > 8);
            CHECK(cut.manipulator != chop.manipulator);
            // Sawing back and forth touches the food far longer than one straight stroke.
            CHECK(touchFrames(cut.frames, cut.primary, cut.secondary[0]) >
                  touchFrames(chop.frames, chop.primary, chop.secondary[0]));
            // The trajectories: the knife reverses along x while cutting, the cleaver never does.
            const auto reversals = [](const Demonstration& d) {
                int n = 0;
                for (size_t f = 2; f < d.primary_trajectory.size(); ++f) {
                    const double d1 = d.primary_trajectory[f][0] - d.primary_trajectory[f - 1][0];
                    const double d0 = d.primary_trajectory[f - 1][0] - d.primary_trajectory[f - 2][0];
                    n += d1 * d0 < 0;
                }
                return n;
            };
            CHECK(reversals(cut) >= 1);
            CHECK(reversals(chop) == 0);
        }
    // A different manipulation does not pass the same comparison.
    CHECK(roleGraphs(generate(Manipulation::Cutting, 0, 0, p)) !=
          roleGraphs(generate(Manipulation::Stirring, 0, 0, p)));
}

TEST_CASE("demonstrations: noise level 2 gives about twice the flickers of level 1")
{
    GeneratorParams p0 = noiseFree(), p1, p2;
    p2.noise_level = 2;
    // Three times the default rate, so that the ratio is measured on enough flickers.
    p1.flicker_probability = p2.flicker_probability = 0.0015;
    const auto clean = trainingSet(31, p0), one = trainingSet(31, p1), two = trainingSet(31, p2);
    int n1 = 0, n2 = 0, logged1 = 0;
    for (size_t i = 0; i < clean.size(); ++i) {
        // The noise does not move the noise-free timeline.
        CHECK(clean[i].frames.size() == one[i].frames.size());
        n1 += countFlickers(clean[i].frames, one[i].frames);
        n2 += countFlickers(clean[i].frames, two[i].frames);
        logged1 += one[i].noise.flickers;
        CHECK(clean[i].noise.flickers == 0);
    }
    INFO("flickers at level 1: " << n1 << ", at level 2: " << n2);
    CHECK(n1 > 20);
    CHECK(double(n2) / n1 > 1.7);
    CHECK(double(n2) / n1 < 2.3);
    CHECK(std::abs(logged1 - n1) <= n1 / 10); // the log agrees up to flickers hidden by occlusions
}

TEST_CASE("demonstrations: spurious segments and occlusions scale with the noise level")
{
    int spurious[3] = {0, 0, 0}, occluded[3] = {0, 0, 0};
    for (int level = 0; level <= 2; ++level) {
        GeneratorParams p;
        p.noise_level = level;
        p.occlusions_per_s = 0.08; // above the default 0.03, for enough occlusions to compare
        for (const auto& d : trainingSet(41, p)) {
            spurious[level] += d.noise.spurious_segments;
            occluded[level] += d.noise.occlusions;
            // Spurious segments are short-lived.
            for (const SegmentInfo& s : d.segments)
                if (s.role == SegmentRole::Spurious) {
                    const auto n = std::count_if(d.frames.begin(), d.frames.end(),
                                                 [&](const SceneGraph& g) { return g.has(s.id); });
                    CHECK(n >= p.spurious_frames_min);
                    CHECK(n <= p.spurious_frames_max);
                }
        }
    }
    CHECK(spurious[0] == 0);
    CHECK(occluded[0] == 0);
    CHECK(spurious[1] > 20);
    CHECK(occluded[1] > 20);
    CHECK(spurious[2] > 1.5 * spurious[1]);
    CHECK(occluded[2] > 1.5 * occluded[1]);
}

TEST_CASE("demonstrations: bystanders never touch anything")
{
    for (double level : {0.0, 1.0, 2.0}) {
        GeneratorParams p;
        p.noise_level = level;
        int bystanders = 0, touches = 0;
        for (const auto& d : trainingSet(51, p)) {
            bystanders += int(d.bystanders.size());
            const std::set<uint32_t> b(d.bystanders.begin(), d.bystanders.end());
            for (const SceneGraph& g : d.frames)
                for (const auto& q : g.touching)
                    touches += b.count(q.first) + b.count(q.second);
        }
        for (const auto& c : chainedSet(51, p)) {
            std::set<uint32_t> b;
            for (const SegmentInfo& s : c.segments)
                if (s.role == SegmentRole::Bystander) b.insert(s.id);
            bystanders += int(b.size());
            for (const SceneGraph& g : c.frames)
                for (const auto& q : g.touching)
                    touches += b.count(q.first) + b.count(q.second);
        }
        INFO("noise level " << level);
        CHECK(bystanders > 100);
        CHECK(touches == 0);
    }
}

TEST_CASE("demonstrations: segment ids, objects, durations and the hands' withdrawal vary between versions")
{
    const GeneratorParams p = noiseFree();
    const auto all = trainingSet(61, p);
    int same_manipulator = 0;
    std::set<size_t> lengths;
    for (size_t i = 0; i < all.size(); ++i) {
        lengths.insert(all[i].frames.size());
        for (size_t j = i + 1; j < all.size(); ++j) {
            if (all[i].kind != all[j].kind) continue;
            std::set<uint32_t> a, b;
            for (const auto& s : all[i].segments)
                a.insert(s.id);
            for (const auto& s : all[j].segments)
                b.insert(s.id);
            CHECK(a != b);
            same_manipulator += all[i].manipulator == all[j].manipulator;
        }
    }
    CHECK(same_manipulator < 10); // of 8 x 105 pairs
    CHECK(lengths.size() > 60);
    // Bystander counts and withdrawal orders vary; the recorded order is the one in the frames.
    std::set<size_t> bystander_counts;
    std::set<WithdrawOrder> orders;
    for (const auto& d : all) {
        bystander_counts.insert(d.bystanders.size());
        if (d.supporter == 0) continue;
        orders.insert(d.withdraw);
        const int m = frameIndexOfLast(d.frames, d.manipulator), s = frameIndexOfLast(d.frames, d.supporter);
        INFO(manipulationName(d.kind) << " actor " << d.actor << " version " << d.version);
        switch (d.withdraw) {
        case WithdrawOrder::ManipulatorFirst:
            CHECK(m < s);
            break;
        case WithdrawOrder::SupporterFirst:
            CHECK(s < m);
            break;
        case WithdrawOrder::Simultaneous:
            CHECK(s == m);
            break;
        }
    }
    CHECK(bystander_counts.size() == 4); // 0..3
    CHECK(orders.size() == 3);
}

TEST_CASE("demonstrations: chained sequences split by the main manipulator into their ground-truth parts")
{
    for (double level : {0.0, 1.0}) {
        GeneratorParams p;
        p.noise_level = level;
        int matching = 0;
        const auto chains = chainedSet(71, p);
        for (const auto& c : chains) {
            INFO(c.name << " at noise level " << level);
            std::vector<std::pair<uint64_t, uint64_t>> truth;
            for (const auto& part : c.parts)
                truth.push_back(part.second);
            REQUIRE(!truth.empty());
            CHECK(truth.front().first == 0);
            CHECK(truth.back().second == c.frames.size());
            for (size_t k = 1; k < truth.size(); ++k)
                CHECK(truth[k].first == truth[k - 1].second);
            matching += decomposeByManipulator(c.frames, c.manipulator) == truth;
            // Each part holds exactly one run of the manipulator touching something.
            for (const auto& range : truth) {
                const auto part = sliceFrames(c.frames, range);
                CHECK(part.size() == range.second - range.first);
                CHECK(part.front().frame == range.first);
                CHECK(decomposeByManipulator(part, c.manipulator).size() == 1);
            }
        }
        CHECK(matching == int(chains.size()));
    }
    // The hand leaving the view between parts: nearly every part then starts and ends without it (the
    // boundary, the middle of the free gap, falls while it is out of view unless the timings say
    // otherwise), and the decomposition is unchanged; by default it stays in view between parts.
    // framedPart gives every part eq. A.1's absent hand at both ends either way.
    for (double leave : {0.0, 1.0}) {
        GeneratorParams p;
        p.chain_hand_leaves_probability = leave;
        int starts_absent = 0, ends_absent = 0, framed_absent = 0, parts = 0;
        for (const auto& c : chainedSet(81, p)) {
            std::vector<std::pair<uint64_t, uint64_t>> truth;
            for (const auto& part : c.parts) {
                truth.push_back(part.second);
                const auto frames = sliceFrames(c.frames, part.second);
                starts_absent += !frames.front().has(c.manipulator);
                ends_absent += !frames.back().has(c.manipulator);
                const auto framed = framedPart(c.frames, part.second, c.manipulator);
                REQUIRE(framed.size() == frames.size());
                framed_absent += !framed.front().has(c.manipulator) && !framed.back().has(c.manipulator);
                // Only free frames change: the touching pairs are those of the slice.
                for (size_t f = 0; f < frames.size(); ++f)
                    CHECK(framed[f].touching == frames[f].touching);
                ++parts;
            }
            CHECK(decomposeByManipulator(c.frames, c.manipulator) == truth);
        }
        INFO("leave probability " << leave);
        CHECK(framed_absent == parts);
        if (leave == 1) {
            CHECK(starts_absent >= parts * 95 / 100);
            CHECK(ends_absent >= parts * 95 / 100);
        } else {
            CHECK(starts_absent == 20); // only the first part
            CHECK(ends_absent == 20);   // and the last
        }
    }
    // Without bridging, a one-frame flicker of the manipulator's touch splits a manipulation.
    std::vector<SceneGraph> frames(30);
    for (size_t f = 0; f < frames.size(); ++f) {
        frames[f].frame = f;
        frames[f].segments = {1, 2};
        if (f >= 5 && f < 25 && f != 15) frames[f].touching = {{1, 2}};
    }
    CHECK(decomposeByManipulator(frames, 1).size() == 1);
    CHECK(decomposeByManipulator(frames, 1, 0).size() == 2);
    CHECK(decomposeByManipulator(frames, 1, 0)[0] == std::make_pair(uint64_t(0), uint64_t(15)));
}
