// Pairing two inputs by what the messages name (a header stamp, a seq, a *_stamp_ns field), never by
// which came first (issue 26). Plain data: no DDS, no message types; the time is passed in (seconds
// on any steady clock), so a test can fake it.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smx {

// Seconds on the steady clock: the `now` a component passes to Pairing.
inline double steadySeconds()
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Each message of a primary stream A (the one an output is made for) is paired with the partner B of
// its key, whichever comes first. The partners are one writer's stream, which comes in key order: once
// a B keyed at or after an A's key has come, no better partner can follow, and the A is decided.
//
// - Match::Nearest: the B of the same key, or with `tolerance` > 0 the nearest within ± tolerance.
// - Match::AtOrBefore: the newest B keyed at or before the A's (a state that holds until the next).
// - Results come in A's key order (an A is decided only after every earlier one: what a stateful
//   consumer, a filter or consecutive images, needs).
// - Bounded: at most `capacity` A's and B's are kept; an A that waited `timeout_s` for its partner, or
//   pushed out by newer ones, comes out without it (Why says which), for the caller to log and skip;
//   with `best_on_timeout`, it takes the best partner that has come instead (why is still Timeout).
// - poll(now, false): nothing waits; every A takes the best partner there is (an optional input that
//   is not being waited for, e.g. no writer of it).
template <class A, class B, class Key = int64_t> class Pairing
{
  public:
    enum class Match { Nearest, AtOrBefore };
    enum class Why {
        Paired,
        NoPartner, // a later partner came, but none of this key (within the tolerance)
        Timeout,   // no partner decided within timeout_s
        Overflow   // more than `capacity` A's were waiting
    };
    struct Options
    {
        Match match = Match::Nearest;
        Key tolerance = 0;
        double timeout_s = 3.0;
        size_t capacity = 64;
        bool best_on_timeout = false;
    };
    struct Result
    {
        Key key;
        A a;
        std::optional<B> b; // empty unless why == Paired (or the best there was: best_on_timeout, poll(now, false))
        Key partner_key;    // b's key (when paired)
        Why why;
        double waited_s; // since the A came
    };

    Pairing() = default;
    explicit Pairing(Options o) : o_(o) {}

    const Options& options() const { return o_; }
    void setTimeout(double seconds) { o_.timeout_s = seconds; }

    void addA(Key k, A a, double now) { as_.insert_or_assign(k, Waiting{std::move(a), now}); }
    void addB(Key k, B b)
    {
        bs_.insert_or_assign(k, std::move(b));
        while (bs_.size() > o_.capacity)
            bs_.erase(bs_.begin());
    }

    // Everything decided by `now`, in key order: A's with their partner, and those without one.
    std::vector<Result> poll(double now, bool wait = true)
    {
        std::vector<Result> out;
        while (as_.size() > o_.capacity)
            take(as_.begin(), std::nullopt, Why::Overflow, now, out);
        while (!as_.empty()) {
            const auto it = as_.begin();
            const Decision d = decide(it->first, !wait);
            if (d.decided)
                take(it, d.partner, d.partner ? Why::Paired : Why::NoPartner, now, out);
            else if (now - it->second.since >= o_.timeout_s)
                take(it, o_.best_on_timeout ? decide(it->first, true).partner : std::nullopt, Why::Timeout, now, out);
            else
                break;
        }
        if (!out.empty()) prune(out.back().key);
        return out;
    }

    // Why an A came out alone, for the log line: "waited 3.0 s", "a later one came", "too many waiting".
    static std::string explain(const Result& r)
    {
        if (r.why == Why::Timeout) {
            char text[48];
            std::snprintf(text, sizeof text, "waited %.1f s", r.waited_s);
            return text;
        }
        if (r.why == Why::NoPartner) return "a later one came";
        if (r.why == Why::Overflow) return "too many waiting";
        return "paired";
    }

    size_t waiting() const { return as_.size(); }
    size_t partners() const { return bs_.size(); }
    // The key of the oldest A still waiting.
    std::optional<Key> oldestWaiting() const
    {
        if (as_.empty()) return std::nullopt;
        return as_.begin()->first;
    }

  private:
    using BIt = typename std::map<Key, B>::const_iterator;
    struct Waiting
    {
        A a;
        double since;
    };
    struct Decision
    {
        bool decided = false;
        std::optional<BIt> partner;
    };

    // Decided once a B keyed at or after k has come (one writer's stream comes in order), or `now`.
    Decision decide(Key k, bool now) const
    {
        Decision d;
        const auto later = bs_.lower_bound(k);
        if (later == bs_.end() && !now) return d;
        d.decided = true;
        if (o_.match == Match::AtOrBefore) {
            if (later != bs_.end() && later->first == k)
                d.partner = later;
            else if (later != bs_.begin())
                d.partner = std::prev(later);
            return d;
        }
        auto best = bs_.end();
        for (auto b = bs_.lower_bound(k - o_.tolerance); b != bs_.end() && b->first <= k + o_.tolerance; ++b)
            if (best == bs_.end() || distance(b->first, k) < distance(best->first, k)) best = b;
        if (best != bs_.end()) d.partner = best;
        return d;
    }

    static Key distance(Key a, Key b) { return a < b ? b - a : a - b; }

    void take(typename std::map<Key, Waiting>::iterator it, const std::optional<BIt>& partner, Why why, double now,
              std::vector<Result>& out)
    {
        Result r{it->first, std::move(it->second.a), std::nullopt, Key{}, why, now - it->second.since};
        if (partner) r.b = (*partner)->second, r.partner_key = (*partner)->first;
        out.push_back(std::move(r));
        as_.erase(it);
    }

    // After the A at `released` (in order: no earlier A follows from its writer): the partners no later A can take.
    void prune(Key released)
    {
        if (o_.match == Match::AtOrBefore) {
            auto keep = bs_.upper_bound(released);
            if (keep != bs_.begin()) --keep; // the state at `released` may hold for the next A too
            bs_.erase(bs_.begin(), keep);
        } else {
            bs_.erase(bs_.begin(), bs_.lower_bound(released - o_.tolerance));
        }
    }

    Options o_;
    std::map<Key, Waiting> as_;
    std::map<Key, B> bs_;
};

} // namespace smx
