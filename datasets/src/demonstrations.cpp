// Demonstration generator: the relation scripts of DEMONSTRATIONS.md rendered into one SceneGraph a
// frame, then the segmentation noise on top.
#include <smx/datasets/demonstrations.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <random>
#include <set>
#include <stdexcept>

namespace smx::datasets {

using sec::SceneGraph;

namespace {

using Rng = std::mt19937_64;
using Pair = std::pair<uint32_t, uint32_t>;
constexpr double kPi = 3.14159265358979323846;

uint64_t splitmix(uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

uint64_t mix(std::initializer_list<uint64_t> parts)
{
    uint64_t h = 0x5eed;
    for (uint64_t p : parts)
        h = splitmix(h ^ splitmix(p));
    return h;
}

// Seed tags: which stream a generator draws from.
enum Stream : uint64_t {
    StructureStream = 1, // counts, orders, choices: shared by Cutting and Chopping
    TimingStream,        // durations, ids, names: per manipulation
    FlickerStream,
    SpuriousStream,
    OcclusionStream,
    ChainStream,
};

double uniform(Rng& r, double lo, double hi)
{
    return std::uniform_real_distribution<double>(lo, hi)(r);
}
int uniformInt(Rng& r, int lo, int hi)
{
    return std::uniform_int_distribution<int>(lo, hi)(r);
}
bool chance(Rng& r, double p)
{
    return uniform(r, 0, 1) < p;
}
template <class T> const T& pick(Rng& r, const std::vector<T>& v)
{
    return v[size_t(uniformInt(r, 0, int(v.size()) - 1))];
}

Pair ordered(uint32_t a, uint32_t b)
{
    return a < b ? Pair(a, b) : Pair(b, a);
}

// Five simulated actors (section 3.1: "5 different individuals"); their habits are this generator's.
struct Actor
{
    double speed;  // duration factor (> 1: slower)
    double jitter; // relative spread of each duration
    WithdrawOrder habit;
};
const Actor kActors[5] = {
    {1.0, 0.10, WithdrawOrder::ManipulatorFirst}, {0.75, 0.20, WithdrawOrder::SupporterFirst},
    {1.3, 0.15, WithdrawOrder::Simultaneous},     {1.0, 0.30, WithdrawOrder::ManipulatorFirst},
    {0.9, 0.10, WithdrawOrder::SupporterFirst},
};

struct Timing
{
    Rng rng;
    Actor actor;
    double fps;
    // A duration drawn from [lo_s, hi_s] seconds, scaled by the actor's habits; at least 2 frames.
    uint64_t frames(double lo_s, double hi_s)
    {
        double s = uniform(rng, lo_s, hi_s) * actor.speed;
        s *= std::clamp(1 + actor.jitter * std::normal_distribution<double>(0, 1)(rng), 0.5, 1.6);
        return std::max<uint64_t>(2, uint64_t(std::lround(s * fps)));
    }
};

class IdPool
{
  public:
    explicit IdPool(Rng& rng) : rng_(rng) {}
    uint32_t next()
    {
        for (;;) {
            const auto id = uint32_t(uniformInt(rng_, 1, 4095));
            if (used_.insert(id).second) return id;
        }
    }

  private:
    Rng& rng_;
    std::set<uint32_t> used_;
};

// A relation script: segments present from frame 0, touches from frame 0, and timed events.
struct Script
{
    enum Op { Appear, Vanish, Touch, Release };
    struct Event
    {
        uint64_t frame;
        Op op;
        uint32_t a, b;
    };
    uint64_t t = 0;
    std::vector<uint32_t> initial;
    std::vector<Pair> initial_touching;
    std::vector<Event> events;

    void wait(uint64_t n) { t += std::max<uint64_t>(n, 1); }
    void appear(uint32_t a) { events.push_back({t, Appear, a, 0}); }
    void vanish(uint32_t a) { events.push_back({t, Vanish, a, 0}); }
    void touch(uint32_t a, uint32_t b) { events.push_back({t, Touch, a, b}); }
    void release(uint32_t a, uint32_t b) { events.push_back({t, Release, a, b}); }

    // Frames 0..t-1; a vanishing segment loses its touches.
    std::vector<SceneGraph> render(double fps) const
    {
        std::set<uint32_t> present(initial.begin(), initial.end());
        std::set<Pair> touching;
        for (const Pair& p : initial_touching)
            touching.insert(ordered(p.first, p.second));
        std::vector<SceneGraph> frames(t);
        size_t e = 0;
        for (uint64_t f = 0; f < t; ++f) {
            for (; e < events.size() && events[e].frame <= f; ++e) {
                const Event& ev = events[e];
                switch (ev.op) {
                case Appear:
                    present.insert(ev.a);
                    break;
                case Vanish:
                    present.erase(ev.a);
                    for (auto it = touching.begin(); it != touching.end();)
                        it = (it->first == ev.a || it->second == ev.a) ? touching.erase(it) : std::next(it);
                    break;
                case Touch:
                    touching.insert(ordered(ev.a, ev.b));
                    break;
                case Release:
                    touching.erase(ordered(ev.a, ev.b));
                    break;
                }
            }
            SceneGraph& g = frames[f];
            g.frame = f;
            g.stamp = double(f) / fps;
            g.segments.assign(present.begin(), present.end());
            for (const Pair& p : touching)
                if (present.count(p.first) && present.count(p.second)) g.touching.push_back(p);
        }
        return frames;
    }
};

// Everything one manipulation's script needs, for single recordings and chains alike.
struct Context
{
    Script& s;
    IdPool& ids;
    Rng& st; // structure stream
    Timing& tm;
    std::vector<SegmentInfo>& segments;
    uint32_t hand;
    bool enter; // the manipulator enters the scene (single recordings, first part of a chain)
    bool leave; // and leaves it at the end
    Context(Script& s_, IdPool& ids_, Rng& st_, Timing& tm_, std::vector<SegmentInfo>& segments_, uint32_t hand_,
            bool enter_, bool leave_)
        : s(s_), ids(ids_), st(st_), tm(tm_), segments(segments_), hand(hand_), enter(enter_), leave(leave_)
    {}
    // Filled by the script.
    uint32_t primary = 0;
    uint32_t supporter = 0;
    std::vector<uint32_t> secondary;
    WithdrawOrder withdraw = WithdrawOrder::ManipulatorFirst;
    uint64_t grasp = 0, release = 0;       // manipulator-primary touch [grasp, release)
    uint64_t contact = 0, contact_end = 0; // primary-secondary touch (cutting, chopping)

    uint32_t object(SegmentRole role, const std::string& name, bool present = true)
    {
        const uint32_t id = ids.next();
        segments.push_back({id, role, name});
        if (present) s.initial.push_back(id);
        if (role == SegmentRole::Secondary) secondary.push_back(id);
        return id;
    }
    uint64_t d(double lo, double hi) { return tm.frames(lo, hi); }

    // A.1's opening: [A N T ...] for manipulator-primary.
    void approach()
    {
        if (enter) {
            s.wait(d(0.3, 0.8));
            s.appear(hand);
        }
        s.wait(d(0.6, 1.2));
        grasp = s.t;
        s.touch(hand, primary);
    }
    // A.1's closing: [... T N A].
    void finish()
    {
        release = s.t;
        s.release(hand, primary);
        s.wait(d(0.5, 1.0));
        if (leave) {
            s.vanish(hand);
            s.wait(d(0.3, 0.8));
        }
    }

    // The supporter hand appears after the manipulator (DEMONSTRATIONS.md: only the order of leaving
    // varies, section 4.1); the manipulator grasps the primary object first, then the supporter holds
    // `held` (the supporter's row thus never holds more T columns than the manipulator's, appendix A's
    // touching frequency).
    void supporterEnters(uint32_t held)
    {
        supporter = ids.next();
        segments.push_back({supporter, SegmentRole::Supporter, "supporting hand"});
        if (enter) {
            s.wait(d(0.3, 0.8));
            s.appear(hand);
            s.wait(d(0.2, 0.5));
        }
        s.appear(supporter);
        s.wait(d(0.5, 1.0));
        grasp = s.t;
        s.touch(hand, primary);
        s.wait(d(0.2, 0.5));
        s.touch(supporter, held);
    }
    // Section 4.1: the hands leave in different orders. The supporter lets go of its object first (or
    // with the manipulator, Simultaneous); the order is that of leaving the scene.
    void withdrawBoth(uint32_t held)
    {
        const auto release_manipulator = [&] {
            release = s.t;
            s.release(hand, primary);
        };
        switch (withdraw) {
        case WithdrawOrder::ManipulatorFirst:
            s.release(supporter, held);
            s.wait(d(0.2, 0.5));
            release_manipulator();
            s.wait(d(0.5, 1.0));
            if (leave) s.vanish(hand);
            s.wait(d(0.2, 0.5));
            s.vanish(supporter);
            break;
        case WithdrawOrder::SupporterFirst:
            s.release(supporter, held);
            s.wait(d(0.5, 1.0));
            s.vanish(supporter);
            s.wait(d(0.2, 0.5));
            release_manipulator();
            s.wait(d(0.5, 1.0));
            if (leave) s.vanish(hand);
            break;
        case WithdrawOrder::Simultaneous:
            release_manipulator();
            s.release(supporter, held);
            s.wait(d(0.5, 1.0));
            s.vanish(supporter);
            if (leave) s.vanish(hand);
            break;
        }
        s.wait(d(0.3, 0.8));
    }
};

WithdrawOrder drawWithdraw(Rng& st, const Actor& actor)
{
    if (chance(st, 0.7)) return actor.habit;
    return WithdrawOrder(uniformInt(st, 0, 2));
}

// ---- The relation scripts (DEMONSTRATIONS.md, one section each) ----

void pushing(Context& c)
{
    c.primary = c.object(SegmentRole::Primary,
                         pick(c.tm.rng, std::vector<std::string>{"box", "cup", "toy car", "ball", "book"}));
    c.approach();
    c.s.wait(c.d(1.0, 2.0)); // pushing across the table
    c.finish();
}

// Putting's and taking's objects: the primary one to carry, and the object it is put on or taken from
// (returned), which half the time stands on another.
uint32_t carriedAndSupport(Context& c)
{
    c.primary =
        c.object(SegmentRole::Primary, pick(c.tm.rng, std::vector<std::string>{"cup", "apple", "small box", "can"}));
    const uint32_t support =
        c.object(SegmentRole::Secondary, pick(c.tm.rng, std::vector<std::string>{"box", "plate", "book"}));
    if (chance(c.st, 0.5)) { // the support stands on another object
        const uint32_t under = c.object(SegmentRole::Secondary, "large box");
        c.s.initial_touching.push_back({support, under});
    }
    return support;
}

void putting(Context& c)
{
    const uint32_t target = carriedAndSupport(c);
    c.approach();
    c.s.wait(c.d(0.8, 1.5)); // lift and carry
    c.s.touch(c.primary, target);
    c.s.wait(c.d(0.3, 0.6));
    c.finish();
}

void taking(Context& c)
{
    const uint32_t base = carriedAndSupport(c);
    c.s.initial_touching.push_back({c.primary, base});
    c.approach();
    c.s.wait(c.d(0.3, 0.6));
    c.s.release(c.primary, base); // lifted off
    c.s.wait(c.d(0.8, 1.5));      // carried down to the table
    c.finish();
}

// The objects under the cover of hiding and uncovering, in view at the start or not.
std::vector<uint32_t> coveredObjects(Context& c, bool inView)
{
    const int hidden = 1; // DEMONSTRATIONS.md, "One covered object"
    std::vector<uint32_t> covered;
    for (int i = 0; i < hidden; ++i)
        covered.push_back(c.object(SegmentRole::Secondary,
                                   pick(c.tm.rng, std::vector<std::string>{"ball", "apple", "toy", "cheese"}), inView));
    return covered;
}

void hiding(Context& c)
{
    c.primary = c.object(SegmentRole::Primary, pick(c.tm.rng, std::vector<std::string>{"bowl", "box", "cup", "bread"}));
    const std::vector<uint32_t> covered = coveredObjects(c, true);
    c.approach();
    c.s.wait(c.d(0.8, 1.5)); // lift and carry over the objects
    for (uint32_t o : covered)
        c.s.touch(c.primary, o);
    c.s.wait(c.d(0.1, 0.3)); // lowered: the covered objects disappear
    for (uint32_t o : covered) {
        c.s.vanish(o);
        c.s.wait(uint64_t(uniformInt(c.tm.rng, 1, 3)));
    }
    c.s.wait(c.d(0.3, 0.6));
    c.finish();
}

void uncovering(Context& c)
{
    c.primary = c.object(SegmentRole::Primary, pick(c.tm.rng, std::vector<std::string>{"bowl", "box", "cup", "lid"}));
    const std::vector<uint32_t> covered = coveredObjects(c, false);
    c.approach();
    c.s.wait(c.d(0.3, 0.6)); // lifted: the objects appear, still touching the cover's rim
    for (uint32_t o : covered) {
        c.s.appear(o);
        c.s.touch(c.primary, o);
    }
    c.s.wait(c.d(0.1, 0.3));
    for (uint32_t o : covered)
        c.s.release(c.primary, o);
    c.s.wait(c.d(0.8, 1.5)); // carried away and put down
    c.finish();
}

void stirring(Context& c)
{
    c.primary = c.object(SegmentRole::Primary, pick(c.tm.rng, std::vector<std::string>{"spoon", "knife", "spatula"}));
    const uint32_t liquid = c.object(SegmentRole::Secondary, "liquid");
    const uint32_t cup =
        c.object(SegmentRole::Secondary, pick(c.tm.rng, std::vector<std::string>{"cup", "bucket", "bowl"}));
    c.s.initial_touching.push_back({liquid, cup});
    // Section 4.2: in stirring "the buckets are the supporters"; no second hand.
    c.approach();
    c.s.wait(c.d(0.5, 1.0));
    c.s.touch(c.primary, liquid);
    for (int k = 0; k < 2; ++k) { // the spoon knocks the wall twice while stirring
        c.s.wait(c.d(0.5, 1.0));
        c.s.touch(c.primary, cup);
        c.s.wait(c.d(0.1, 0.3));
        c.s.release(c.primary, cup);
    }
    c.s.wait(c.d(0.5, 1.0));
    c.s.release(c.primary, liquid);
    c.s.wait(c.d(0.4, 0.8));
    c.finish();
}

// Cutting and Chopping: one relation script; `chop` changes durations only (section 4.1).
void cuttingOrChopping(Context& c, bool chop)
{
    c.primary = c.object(SegmentRole::Primary,
                         chop ? pick(c.tm.rng, std::vector<std::string>{"cleaver", "knife", "axe"})
                              : pick(c.tm.rng, std::vector<std::string>{"knife", "bread knife", "spatula"}));
    const std::string food =
        pick(c.tm.rng, std::vector<std::string>{"cucumber", "sausage", "banana", "bread", "cheese"});
    const uint32_t whole = c.object(SegmentRole::Secondary, food);
    const uint32_t piece = c.object(SegmentRole::Secondary, "piece of " + food, false);
    c.withdraw = drawWithdraw(c.st, c.tm.actor);
    c.supporterEnters(whole);
    c.s.wait(chop ? c.d(0.8, 1.4) : c.d(0.5, 1.0)); // chopping raises the tool higher
    c.contact = c.s.t;
    c.s.touch(c.primary, whole);
    c.s.wait(chop ? c.d(0.15, 0.4) : c.d(1.5, 3.0)); // one stroke down vs sawing back and forth
    c.s.appear(piece);                               // cut through: a new segment
    c.s.touch(c.primary, piece);
    c.s.wait(chop ? c.d(0.1, 0.2) : c.d(0.3, 0.6));
    c.contact_end = c.s.t;
    c.s.release(c.primary, whole);
    c.s.release(c.primary, piece);
    c.s.wait(c.d(0.4, 0.8));
    c.withdrawBoth(whole);
}

void pouring(Context& c)
{
    c.primary = c.object(SegmentRole::Primary, pick(c.tm.rng, std::vector<std::string>{"cup", "bottle", "jug"}));
    const uint32_t target =
        c.object(SegmentRole::Secondary, pick(c.tm.rng, std::vector<std::string>{"bowl", "glass", "pot"}));
    const uint32_t stream = c.object(SegmentRole::Secondary, "stream of liquid", false);
    c.approach();
    c.s.wait(c.d(1.1, 2.0)); // lift, carry over the target, tilt
    c.s.appear(stream);
    c.s.touch(c.primary, stream);
    c.s.wait(c.d(0.1, 0.2)); // the stream falls
    c.s.touch(stream, target);
    c.s.wait(c.d(1.0, 2.5));
    c.s.release(c.primary, stream); // tilted back: the stream comes off the spout
    c.s.wait(c.d(0.1, 0.2));
    c.s.vanish(stream);
    c.s.wait(c.d(0.8, 1.5)); // carried back and put down
    c.finish();
}

void script(Context& c, Manipulation kind)
{
    switch (kind) {
    case Manipulation::Pushing:
        return pushing(c);
    case Manipulation::Hiding:
        return hiding(c);
    case Manipulation::Putting:
        return putting(c);
    case Manipulation::Stirring:
        return stirring(c);
    case Manipulation::Cutting:
        return cuttingOrChopping(c, false);
    case Manipulation::Chopping:
        return cuttingOrChopping(c, true);
    case Manipulation::Taking:
        return taking(c);
    case Manipulation::Uncovering:
        return uncovering(c);
    case Manipulation::Pouring:
        return pouring(c);
    }
}

void addBystanders(Context& c, const GeneratorParams& p)
{
    static const std::vector<std::string> names{"plant", "mug", "phone", "bottle", "toy", "book", "box"};
    const int n = uniformInt(c.st, 0, std::max(0, p.bystanders_max));
    for (int i = 0; i < n; ++i)
        c.object(SegmentRole::Bystander, pick(c.tm.rng, names));
}

// ---- Noise ----

int poisson(Rng& r, double mean)
{
    return mean <= 0 ? 0 : std::poisson_distribution<int>(mean)(r);
}

bool touchesIn(const SceneGraph& g, const Pair& p)
{
    return std::find(g.touching.begin(), g.touching.end(), p) != g.touching.end();
}

void removeSegment(SceneGraph& g, uint32_t id)
{
    g.segments.erase(std::remove(g.segments.begin(), g.segments.end(), id), g.segments.end());
    g.touching.erase(std::remove_if(g.touching.begin(), g.touching.end(),
                                    [id](const Pair& q) { return q.first == id || q.second == id; }),
                     g.touching.end());
}

// Flickers, then occlusions, then spurious segments; each from its own stream so that the noise-free
// timeline and each noise kind's draws do not depend on the others or on the noise level.
NoiseCounts addNoise(std::vector<SceneGraph>& frames, const GeneratorParams& p, uint64_t seed, IdPool& ids,
                     std::vector<SegmentInfo>& segments)
{
    NoiseCounts n;
    const double level = std::max(0.0, p.noise_level);
    if (level == 0 || frames.size() < 3) return n;
    const std::vector<SceneGraph> clean = frames;
    const double seconds = double(frames.size()) / p.frame_rate_hz;

    Rng flick(mix({seed, FlickerStream}));
    std::set<Pair> flickered_before;
    for (size_t f = 1; f + 1 < clean.size(); ++f) {
        std::set<Pair> now;
        for (const Pair& q : clean[f].touching) {
            const double u = uniform(flick, 0, 1); // drawn for every candidate at every level
            if (!touchesIn(clean[f - 1], q) || !touchesIn(clean[f + 1], q) || flickered_before.count(q)) continue;
            if (u < p.flicker_probability * level) {
                auto& t = frames[f].touching;
                t.erase(std::remove(t.begin(), t.end(), q), t.end());
                now.insert(q);
                ++n.flickers;
            }
        }
        flickered_before = std::move(now);
    }

    std::vector<uint32_t> occludable, touchable;
    for (const SegmentInfo& s : segments) {
        if (s.role == SegmentRole::Secondary || s.role == SegmentRole::Bystander) occludable.push_back(s.id);
        if (s.role == SegmentRole::Secondary || s.role == SegmentRole::Primary) touchable.push_back(s.id);
    }

    Rng occ(mix({seed, OcclusionStream}));
    const int occlusions = poisson(occ, p.occlusions_per_s * level * seconds);
    for (int k = 0; k < occlusions && !occludable.empty(); ++k) {
        const auto start = size_t(uniformInt(occ, 0, int(frames.size()) - 1));
        const int len =
            uniformInt(occ, p.occlusion_frames_min, std::max(p.occlusion_frames_min, p.occlusion_frames_max));
        const uint32_t id = pick(occ, occludable);
        // An occlusion is a gap: the object is seen in the frame before and in the frame after it (one
        // running into the end, or from the start, would be a disappearance or an appearance).
        const size_t end = start + size_t(len);
        if (start == 0 || end >= frames.size() || !frames[start - 1].has(id) || !frames[start].has(id) ||
            !frames[end].has(id))
            continue;
        for (size_t f = start; f < end; ++f)
            removeSegment(frames[f], id);
        ++n.occlusions;
    }

    Rng spur(mix({seed, SpuriousStream}));
    const int spurious = poisson(spur, p.spurious_segments_per_s * level * seconds);
    for (int k = 0; k < spurious; ++k) {
        const auto start = size_t(uniformInt(spur, 0, int(frames.size()) - 1));
        const int len = uniformInt(spur, p.spurious_frames_min, std::max(p.spurious_frames_min, p.spurious_frames_max));
        const uint32_t partner = (!touchable.empty() && chance(spur, 0.5)) ? pick(spur, touchable) : 0;
        const uint32_t id = ids.next();
        segments.push_back({id, SegmentRole::Spurious, "noise"});
        for (size_t f = start; f < std::min(frames.size(), start + size_t(len)); ++f) {
            frames[f].segments.push_back(id);
            if (partner != 0 && frames[f].has(partner)) frames[f].touching.push_back(ordered(id, partner));
        }
        ++n.spurious_segments;
    }

    for (SceneGraph& g : frames)
        g.normalize();
    return n;
}

// ---- Trajectory of the primary object ----

std::vector<std::array<double, 3>> trajectory(const Context& c, Manipulation kind, size_t n, double fps)
{
    std::vector<std::array<double, 3>> out(n);
    const std::array<double, 3> from{0.0, 0.0, 0.0}, to{0.3, 0.1, 0.0};
    for (size_t f = 0; f < n; ++f) {
        const double t = double(f) / fps;
        double a = 0;
        if (f >= c.release)
            a = 1;
        else if (f > c.grasp)
            a = double(f - c.grasp) / double(std::max<uint64_t>(1, c.release - c.grasp));
        const double smooth = a * a * (3 - 2 * a);
        std::array<double, 3> x{from[0] + smooth * (to[0] - from[0]), from[1] + smooth * (to[1] - from[1]),
                                0.1 * std::sin(kPi * a)};
        if (kind == Manipulation::Cutting && f >= c.contact && f < c.contact_end) {
            x[0] += 0.04 * std::sin(2 * kPi * 1.5 * t); // sawing back and forth
            x[2] = 0.02;
        }
        if (kind == Manipulation::Chopping && f > c.grasp && f < c.contact_end) {
            // Lifted straight up after the grasp, dropped straight down at the contact.
            const double up =
                f < c.contact ? double(f - c.grasp) / double(std::max<uint64_t>(1, c.contact - c.grasp)) : 0;
            x[0] = from[0];
            x[2] = 0.15 * up;
        }
        out[f] = x;
    }
    return out;
}

} // namespace

const std::vector<Manipulation>& trainingManipulations()
{
    static const std::vector<Manipulation> kinds{
        Manipulation::Pushing, Manipulation::Hiding,   Manipulation::Putting, Manipulation::Stirring,
        Manipulation::Cutting, Manipulation::Chopping, Manipulation::Taking,  Manipulation::Uncovering};
    return kinds;
}

namespace {

// The names, in the order of the enums.
constexpr const char* kManipulationNames[] = {"pushing",  "hiding", "putting",    "stirring", "cutting",
                                              "chopping", "taking", "uncovering", "pouring"};
constexpr const char* kRoleNames[] = {"manipulator", "supporter", "primary", "secondary", "bystander", "spurious"};

} // namespace

std::string manipulationName(Manipulation m)
{
    const size_t i = size_t(m);
    return i < std::size(kManipulationNames) ? kManipulationNames[i] : "?";
}

Manipulation manipulationFromName(const std::string& name)
{
    const size_t n = std::size(kManipulationNames);
    std::string expected;
    for (size_t i = 0; i < n; ++i) {
        if (kManipulationNames[i] == name) return Manipulation(i);
        if (i > 0) expected += i + 1 == n ? " or " : ", ";
        expected += kManipulationNames[i];
    }
    throw std::invalid_argument("manipulation '" + name + "': expected " + expected);
}

std::string segmentRoleName(SegmentRole r)
{
    const size_t i = size_t(r);
    return i < std::size(kRoleNames) ? kRoleNames[i] : "?";
}

Demonstration generate(Manipulation kind, int actor, int version, const GeneratorParams& params)
{
    if (actor < 0 || actor > 4) throw std::invalid_argument("actor " + std::to_string(actor) + ": expected 0..4");
    if (version < 0) throw std::invalid_argument("version " + std::to_string(version) + ": expected >= 0");
    if (!(params.frame_rate_hz > 0)) throw std::invalid_argument("frame_rate_hz must be positive");
    // Cutting and Chopping share the structure stream: the same choices, hence the same relations.
    const uint64_t family = uint64_t(kind == Manipulation::Chopping ? Manipulation::Cutting : kind);
    Rng st(mix({params.seed, StructureStream, family, uint64_t(actor), uint64_t(version)}));
    Timing tm{Rng(mix({params.seed, TimingStream, uint64_t(kind), uint64_t(actor), uint64_t(version)})), kActors[actor],
              params.frame_rate_hz};
    IdPool ids(tm.rng);

    Demonstration d;
    d.kind = kind;
    d.actor = actor;
    d.version = version;
    Script s;
    d.manipulator = ids.next();
    d.segments.push_back({d.manipulator, SegmentRole::Manipulator, "hand"});
    Context c{s, ids, st, tm, d.segments, d.manipulator, true, true};
    addBystanders(c, params);
    script(c, kind);

    d.frames = s.render(params.frame_rate_hz);
    d.primary = c.primary;
    d.supporter = c.supporter;
    d.secondary = c.secondary;
    d.withdraw = c.withdraw;
    for (const SegmentInfo& i : d.segments)
        if (i.role == SegmentRole::Bystander) d.bystanders.push_back(i.id);
    d.primary_trajectory = trajectory(c, kind, d.frames.size(), params.frame_rate_hz);
    d.noise = addNoise(d.frames, params, mix({params.seed, uint64_t(kind), uint64_t(actor), uint64_t(version)}), ids,
                       d.segments);
    return d;
}

std::vector<Demonstration> trainingSet(uint64_t seed, const GeneratorParams& params)
{
    GeneratorParams p = params;
    p.seed = seed;
    std::vector<Demonstration> out;
    for (Manipulation m : trainingManipulations())
        for (int a = 0; a < 5; ++a)
            for (int v = 0; v < 3; ++v)
                out.push_back(generate(m, a, v, p));
    return out;
}

std::vector<Demonstration> pouringSet(uint64_t seed, const GeneratorParams& params)
{
    GeneratorParams p = params;
    p.seed = seed;
    std::vector<Demonstration> out;
    for (int a = 0; a < 5; ++a)
        for (int v = 0; v < 3; ++v)
            out.push_back(generate(Manipulation::Pouring, a, v, p));
    return out;
}

namespace {

struct ChainTemplate
{
    const char* task;
    std::vector<Manipulation> parts;
};

using M = Manipulation;
// 17 chains of 5 and 3 of 6 manipulations: 103 (section 4.3). The tasks are this generator's.
const std::vector<ChainTemplate>& chainTemplates()
{
    static const std::vector<ChainTemplate> t{
        {"making a sandwich", {M::Taking, M::Putting, M::Cutting, M::Putting, M::Hiding}},
        {"making a sandwich", {M::Uncovering, M::Taking, M::Chopping, M::Putting, M::Hiding, M::Pushing}},
        {"making a sandwich", {M::Taking, M::Cutting, M::Putting, M::Putting, M::Hiding}},
        {"making a sandwich", {M::Taking, M::Putting, M::Chopping, M::Putting, M::Pushing}},
        {"preparing a breakfast", {M::Uncovering, M::Pouring, M::Stirring, M::Putting, M::Pushing}},
        {"preparing a breakfast", {M::Taking, M::Pouring, M::Stirring, M::Hiding, M::Pushing}},
        {"preparing a breakfast", {M::Pouring, M::Stirring, M::Cutting, M::Putting, M::Taking, M::Pushing}},
        {"preparing a breakfast", {M::Uncovering, M::Taking, M::Putting, M::Pouring, M::Stirring}},
        {"making a salad", {M::Cutting, M::Chopping, M::Putting, M::Stirring, M::Hiding}},
        {"making a salad", {M::Taking, M::Chopping, M::Cutting, M::Pushing, M::Stirring}},
        {"making a salad", {M::Uncovering, M::Cutting, M::Putting, M::Pouring, M::Stirring}},
        {"making tea", {M::Taking, M::Putting, M::Pouring, M::Stirring, M::Pushing}},
        {"making tea", {M::Uncovering, M::Pouring, M::Stirring, M::Hiding, M::Pushing}},
        {"cleaning the table", {M::Taking, M::Pushing, M::Putting, M::Hiding, M::Pushing}},
        {"cleaning the table", {M::Uncovering, M::Taking, M::Pushing, M::Putting, M::Hiding}},
        {"cleaning the table", {M::Pushing, M::Taking, M::Putting, M::Uncovering, M::Taking, M::Hiding}},
        {"serving", {M::Uncovering, M::Taking, M::Putting, M::Pouring, M::Pushing}},
        {"serving", {M::Taking, M::Putting, M::Cutting, M::Hiding, M::Pushing}},
        {"cooking", {M::Uncovering, M::Chopping, M::Putting, M::Stirring, M::Hiding}},
        {"cooking", {M::Pouring, M::Chopping, M::Stirring, M::Taking, M::Putting}},
    };
    return t;
}

} // namespace

std::vector<ChainedSequence> chainedSet(uint64_t seed, const GeneratorParams& params)
{
    std::vector<ChainedSequence> out;
    const auto& templates = chainTemplates();
    for (size_t i = 0; i < templates.size(); ++i) {
        const int actor = int(i % 5);
        Rng st(mix({seed, ChainStream, StructureStream, i}));
        Timing tm{Rng(mix({seed, ChainStream, TimingStream, i})), kActors[actor], params.frame_rate_hz};
        IdPool ids(tm.rng);
        ChainedSequence ch;
        ch.name = std::string(templates[i].task) + " " + std::to_string(i + 1);
        ch.manipulator = ids.next();
        ch.segments.push_back({ch.manipulator, SegmentRole::Manipulator, "hand"});
        Script s;
        std::vector<std::pair<uint64_t, uint64_t>> touched; // [grasp, release) of each part
        {
            Context by{s, ids, st, tm, ch.segments, ch.manipulator, false, false};
            addBystanders(by, params);
        }
        const auto& kinds = templates[i].parts;
        // leaves[k]: the hand leaves the view after part k (always after the last).
        std::vector<bool> leaves(kinds.size(), true);
        for (size_t k = 0; k + 1 < kinds.size(); ++k)
            leaves[k] = chance(st, params.chain_hand_leaves_probability);
        for (size_t k = 0; k < kinds.size(); ++k) {
            Context c{s, ids, st, tm, ch.segments, ch.manipulator, k == 0 || leaves[k - 1], leaves[k]};
            script(c, kinds[k]);
            touched.push_back({c.grasp, c.release});
        }
        ch.frames = s.render(params.frame_rate_hz);
        for (size_t k = 0; k < kinds.size(); ++k) {
            const uint64_t begin = k == 0 ? 0 : (touched[k - 1].second + touched[k].first) / 2;
            const uint64_t end =
                k + 1 == kinds.size() ? ch.frames.size() : (touched[k].second + touched[k + 1].first) / 2;
            ch.parts.push_back({kinds[k], {begin, end}});
        }
        ch.noise = addNoise(ch.frames, params, mix({seed, ChainStream, i}), ids, ch.segments);
        out.push_back(std::move(ch));
    }
    return out;
}

} // namespace smx::datasets
