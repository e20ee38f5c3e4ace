// Steps that observe: wait (for component states or a message), watch (collect a topic's
// arrivals) and expect (counts, fields, sequence numbers and gaps within a time).
#include "steps.h"

#include "watch.h"

#include <fmt/format.h>

namespace smx::test {
namespace {

std::string joined(const std::vector<std::string>& v)
{
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

// A condition in a label: "3", "ge 3", "ge 3, lt 9".
std::string conditionText(const YAML::Node& c)
{
    if (c.IsScalar()) return c.Scalar();
    if (!c.IsMap()) return "...";
    std::string s;
    for (const auto& kv : c) {
        s += (s.empty() ? "" : ", ") + kv.first.Scalar() + " " + (kv.second.IsScalar() ? kv.second.Scalar() : "...");
    }
    return s;
}

// A map of field path -> condition (checked for shape; operators are checked by the codec).
void checkConditions(const Opts& o, const std::string& name)
{
    if (!o.has(name)) return;
    if (!o.get(name).IsMap()) o.fail(name, "expected a map of field path -> condition");
    o.tree(name);
}

// The count condition: a number (at least that many) or a map of operators.
YAML::Node countCondition(const Opts& o, const std::string& fallbackGe)
{
    if (!o.has("count")) {
        YAML::Node c;
        c["ge"] = fallbackGe;
        return c;
    }
    YAML::Node c = o.tree("count");
    if (c.IsScalar()) {
        YAML::Node ge;
        ge["ge"] = c;
        return ge;
    }
    return c;
}

// ---- wait ----------------------------------------------------------------------------------------

std::vector<std::string> waitComponents(const Opts& o)
{
    if (o.has("component")) return {o.str("component")};
    return o.strings("components");
}

void checkWait(const Opts& o, Vars&)
{
    const int forms = int(o.has("component")) + int(o.has("components")) + int(o.has("topic"));
    if (forms != 1) o.fail("component", "give one of `component:`, `components:` (a list or all) and `topic:`");
    if (o.has("topic")) {
        if (o.has("state")) o.fail("state", "`state:` is for components, not topics");
        o.str("type");
        if (o.has("count") && !o.get("count").IsScalar() && !o.get("count").IsMap()) o.fail("count", "expected a number or a condition");
        o.tree("count");
    } else {
        waitComponents(o);
        o.tree("state");
    }
    checkConditions(o, "where");
}

std::string labelWait(const Opts& o)
{
    if (o.has("topic")) {
        return fmt::format("wait {} {}{}", o.str("topic"), o.has("count") ? "count " + conditionText(o.get("count")) + " " : "",
                           o.has("where") ? "matching" : "message");
    }
    const YAML::Node st = o.get("state");
    std::string who = joined(waitComponents(o));
    if (who == "all") who = "all components";
    return fmt::format("wait {} {}", who, st ? conditionText(st) : "connected");
}

// A step's `topic:`, with its `where:`, into `spec`; its message type (named by `type:`, else the
// topic's, discovered by the deadline), null with `why` when none is known.
const msg::MessageType* watchedTopic(Context& ctx, const Opts& o, Clock::time_point deadline, WatchSpec& spec,
                                     std::string& why)
{
    spec.topic = o.str("topic");
    spec.where = o.tree("where");
    return ctx.topicType(spec.topic, o.str("type"), deadline, &why);
}

Outcome waitTopic(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    std::string why;
    WatchSpec spec;
    const msg::MessageType* type = watchedTopic(ctx, o, deadline, spec, why);
    if (!type) return {false, "", why};
    Watch w(ctx, spec, *type);
    const YAML::Node count = countCondition(o, "1");
    std::string countWhy;
    const bool ok = w.waitFor(
        [&](const WatchStats& s) { return msgyaml::matches(YAML::Node(s.count), count, "count", &countWhy); },
        deadline, &why);
    const WatchStats s = w.stats();
    const std::string detail = fmt::format("{} matching of {} received", s.count, s.received);
    if (ok) return {true, detail, ""};
    if (why.empty()) why = countWhy + (s.firstMismatch.empty() ? "" : "; " + s.firstMismatch);
    return {false, detail, why};
}

// A ComponentStatus as YAML, with its key-value lists (properties, metrics) as maps and its ports by
// name (each with invalid_kinds as a map), so that `where: {metrics.pushes: 3,
// properties.concavity_tolerance_deg: 0, ports.cloud.invalid: 6}` reads naturally.
YAML::Node statusYaml(Context& ctx, const msg::ComponentStatus& st)
{
    YAML::Node y = msgyaml::toYaml(ctx.schema, msg::typeOf<msg::ComponentStatus>(), &st);
    for (const char* list : {"properties", "metrics"}) {
        YAML::Node m(YAML::NodeType::Map);
        for (const msg::KeyValue& kv : list == std::string("metrics") ? st.metrics() : st.properties()) m[kv.key()] = kv.value();
        y[list] = m;
    }
    YAML::Node ports(YAML::NodeType::Map);
    for (size_t i = 0; i < st.ports().size(); ++i) {
        YAML::Node p = y["ports"][i];
        YAML::Node kinds(YAML::NodeType::Map);
        for (const msg::KeyValue& kv : st.ports()[i].invalid_kinds()) kinds[kv.key()] = kv.value();
        p["invalid_kinds"] = kinds;
        ports[st.ports()[i].name()] = p;
    }
    y["ports"] = ports;
    return y;
}

// The value at a dotted path ("metrics.pushes") in a YAML map; undefined when absent.
YAML::Node at(const YAML::Node& root, const std::string& path)
{
    YAML::Node n = root;
    size_t p = 0;
    while (p <= path.size()) {
        const size_t e = std::min(path.find('.', p), path.size());
        const std::string part = path.substr(p, e - p);
        if (!n.IsMap() || !n[part]) return YAML::Node(YAML::NodeType::Undefined);
        n.reset(n[part]); // reset rebinds; `=` would overwrite the parent
        p = e + 1;
    }
    return n;
}

Outcome runWait(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    if (o.has("topic")) return waitTopic(ctx, o, deadline);
    std::vector<std::string> names = waitComponents(o);
    if (names.size() == 1 && names[0] == "all") names = ctx.launchedComponents();
    if (names.empty()) return {false, "", "no components (`all`: nothing launched)"};
    YAML::Node state = o.has("state") ? o.tree("state") : YAML::Node("connected");
    const YAML::Node where = o.tree("where");
    std::map<std::string, std::string> now; // component -> what it is, for the report
    auto pred = [&](const StatusWatcher::Statuses& all) {
        bool ok = true;
        for (const std::string& n : names) {
            auto it = all.find(n);
            if (it == all.end()) {
                now[n] = "no status";
                ok = false;
                continue;
            }
            const msg::ComponentStatus& st = it->second;
            now[n] = fmt::format("{} (pid {}{})", st.state(), st.pid(), st.last_error().empty() ? "" : ": " + st.last_error());
            std::string why;
            if (!msgyaml::matches(YAML::Node(st.state()), state, "state", &why)) {
                ok = false;
                continue;
            }
            if (where.IsMap()) {
                const YAML::Node y = statusYaml(ctx, st);
                for (const auto& c : where) {
                    const std::string path = c.first.Scalar();
                    const YAML::Node v = at(y, path);
                    if (!v.IsDefined()) {
                        now[n] += "; no " + path;
                        ok = false;
                    } else if (!msgyaml::matches(v, c.second, path, &why)) {
                        now[n] += "; " + why;
                        ok = false;
                    }
                }
            }
        }
        return ok;
    };
    std::string why;
    bool ok = false;
    while (!(ok = ctx.status.waitFor(pred, std::chrono::milliseconds(100)))) {
        if (const Background* dead = ctx.deadLaunch()) {
            why = fmt::format("launch '{}' {} (log {}):\n{}", dead->name, describeStatus(dead->status), dead->log,
                              tail(dead->log, 8));
            break;
        }
        if (Clock::now() >= deadline) break;
    }
    std::string detail;
    for (const std::string& n : names) detail += (detail.empty() ? "" : ", ") + n + " " + now[n];
    if (ok) return {true, names.size() > 4 ? fmt::format("{} components", names.size()) : detail, ""};
    return {false, detail, why.empty() ? "not in that state by the timeout" : why};
}

// ---- watch ---------------------------------------------------------------------------------------

void checkWatch(const Opts& o, Vars& vars)
{
    o.requiredStr("topic");
    const std::string name = o.requiredStr("as");
    if (vars.named.count(name)) o.fail("as", fmt::format("'{}' is already the name of a {} step", name, vars.named[name]));
    vars.named[name] = "watch";
    o.str("type");
    o.str("sequence");
    o.optNum("writers");
    checkConditions(o, "where");
    checkConditions(o, "every");
}

std::string labelWatch(const Opts& o) { return fmt::format("watch {} as {}", o.str("topic"), o.str("as")); }

Outcome runWatch(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    std::string why;
    WatchSpec spec;
    const msg::MessageType* type = watchedTopic(ctx, o, deadline, spec, why);
    if (!type) return {false, "", why};
    spec.sequence = o.str("sequence", "header.seq");
    spec.every = o.tree("every");
    const std::string name = o.str("as");
    Watch& w = *(ctx.watches[name] = std::make_unique<Watch>(ctx, spec, *type));
    // `writers: N`: matched with N writers before the next step, so that nothing they send is missed.
    const int writers = int(o.num("writers", 0));
    if (writers > 0 && !w.waitMatched(writers, deadline, &why)) {
        return {false, fmt::format("{} of {} writers matched", w.matched(), writers), why};
    }
    return {true, fmt::format("{} ({}), {} writer(s) matched", spec.topic, type->name, w.matched()), ""};
}

// ---- expect --------------------------------------------------------------------------------------

void checkExpect(const Opts& o, Vars& vars)
{
    if (o.has("topic") == o.has("watch")) o.fail("topic", "give one of `topic:` and `watch:`");
    if (o.has("watch")) {
        const std::string w = o.str("watch");
        if (!vars.named.count(w) || vars.named[w] != "watch") o.fail("watch", fmt::format("no earlier watch is `as: {}`", w));
        for (const char* k : {"where", "every", "type", "sequence"}) {
            if (o.has(k)) o.fail(k, fmt::format("`{}:` belongs to the watch step", k));
        }
    }
    o.str("type");
    o.str("sequence");
    checkConditions(o, "where");
    checkConditions(o, "every");
    o.tree("count");
    o.optNum("within");
    o.flag("no_loss", false);
    o.flag("no_duplicates", false);
    if (o.has("max_gap")) {
        const YAML::Node g = o.get("max_gap");
        if (g.IsScalar()) {
            o.optNum("max_gap");
        } else if (g.IsMap()) {
            const Opts sub(g, o.key("max_gap"), "", "", o.vars(), false);
            for (const auto& kv : g) {
                const std::string k = kv.first.Scalar();
                if (k != "le" && k != "plus_ms") o.failAt(kv.first, o.key("max_gap") + "." + k, "unknown (le: seconds, plus_ms: [ms...])");
            }
            sub.optNum("le");
            sub.strings("plus_ms");
        } else {
            o.fail("max_gap", "expected seconds or {le: seconds, plus_ms: [...]}");
        }
    }
}

std::string labelExpect(const Opts& o)
{
    std::string s = "expect " + (o.has("watch") ? o.str("watch") : o.str("topic"));
    if (o.has("count")) s += " count " + conditionText(o.get("count"));
    if (o.has("every") && o.get("every").IsMap()) {
        for (const auto& kv : o.get("every")) s += ", every " + kv.first.Scalar() + " " + conditionText(kv.second);
    }
    if (o.flag("no_loss", false)) s += ", no loss";
    if (o.flag("no_duplicates", false)) s += ", no duplicates";
    if (o.has("max_gap")) s += ", max gap";
    return s;
}

// The largest gap allowed: le (s) plus the largest of plus_ms (ms). Throws on a bad value.
double gapLimit(const Opts& o, std::string* text)
{
    const YAML::Node g = o.get("max_gap");
    if (g.IsScalar()) {
        const double v = o.num("max_gap", 0);
        *text = fmt::format("{:.3f} s", v);
        return v;
    }
    const Opts sub(g, o.key("max_gap"), "", "", o.vars(), true);
    const double le = sub.num("le", 0);
    double plus = 0;
    for (const std::string& p : sub.strings("plus_ms")) plus = std::max(plus, std::stod(p));
    *text = fmt::format("{:.3f} s + {:.1f} ms", le, plus);
    return le + plus / 1000.0;
}

Outcome runExpect(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    if (o.has("within")) deadline = std::min(deadline, Clock::now() + std::chrono::milliseconds(int(o.num("within", 0) * 1000)));
    std::unique_ptr<Watch> own;
    Watch* w = nullptr;
    std::string why;
    if (o.has("watch")) {
        w = ctx.watches.at(o.str("watch")).get();
    } else {
        const msg::MessageType* type = ctx.topicType(o.str("topic"), o.str("type"), deadline, &why);
        if (!type) return {false, "", why};
        WatchSpec spec;
        spec.topic = o.str("topic");
        spec.sequence = o.str("sequence", "header.seq");
        spec.where = o.tree("where");
        spec.every = o.tree("every");
        own = std::make_unique<Watch>(ctx, spec, *type);
        w = own.get();
    }
    const YAML::Node count = countCondition(o, "1");
    const bool noLoss = o.flag("no_loss", false), noDup = o.flag("no_duplicates", false);
    std::string limitText;
    double limit = 0;
    try {
        if (o.has("max_gap")) limit = gapLimit(o, &limitText);
    } catch (const std::exception& e) {
        return {false, "", std::string("max_gap: ") + e.what()};
    }
    // What cannot get better by waiting ends the wait: a duplicate, a gap in the sequence numbers,
    // a gap in time too large, a message against `every`.
    auto broken = [&](const WatchStats& s) {
        return (noDup && s.duplicates) || (noLoss && s.missing) || (o.has("max_gap") && s.maxGapS > limit) ||
               !s.firstMismatch.empty();
    };
    std::string countWhy;
    auto holds = [&](const WatchStats& s) {
        return msgyaml::matches(YAML::Node(s.count), count, "count", &countWhy) && !broken(s);
    };
    const bool ok = w->waitFor([&](const WatchStats& s) { return holds(s) || broken(s); }, deadline, &why) &&
                    holds(w->stats());
    const WatchStats s = w->stats();
    std::string detail = fmt::format("count {} (received {})", s.count, s.received);
    if (o.has("max_gap") || noLoss) {
        detail += fmt::format(", largest gap {:.3f} s{}", s.maxGapS, s.gapWhere.empty() ? "" : " (largest: " + s.gapWhere + ")");
    }
    if (o.has("max_gap")) detail += ", limit " + limitText;
    if (noLoss || noDup) detail += fmt::format(", {} missing, {} duplicates", s.missing, s.duplicates);
    if (noLoss || noDup) detail += "; " + s.sequences;
    if (ok) return {true, detail, ""};
    std::vector<std::string> whys;
    if (!why.empty()) whys.push_back(why);
    if (!msgyaml::matches(YAML::Node(s.count), count, "count", &countWhy)) whys.push_back(countWhy);
    if (noLoss && s.missing) whys.push_back("missing " + s.missingList);
    if (noDup && s.duplicates) whys.push_back("duplicated " + s.duplicateList);
    if (o.has("max_gap") && s.maxGapS > limit) whys.push_back(fmt::format("gap {:.3f} s > {}", s.maxGapS, limitText));
    if (!s.firstMismatch.empty()) whys.push_back(s.firstMismatch);
    return {false, detail, joined(whys)};
}

}  // namespace

std::vector<StepKind> flowSteps()
{
    return {
        {"wait", {"component", "components", "state", "topic", "type", "where", "count"}, 30, checkWait, labelWait, runWait},
        {"watch", {"topic", "type", "sequence", "where", "every", "writers"}, 10, checkWatch, labelWatch, runWatch},
        {"expect",
         {"topic", "watch", "type", "sequence", "where", "every", "count", "within", "no_loss", "no_duplicates", "max_gap"},
         30,
         checkExpect,
         labelExpect,
         runExpect},
    };
}

}  // namespace smx::test
