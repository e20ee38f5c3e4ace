// compare: the messages of one topic in two MCAP recordings, matched by a key field (cloud_seq),
// field by field; e.g. a live run's segments against those of the same clouds replayed.
#include "steps.h"

#include <smx/mcap.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace smx::test {
namespace {

void checkCompare(const Opts& o, Vars&)
{
    o.requiredStr("a");
    o.requiredStr("b");
    o.requiredStr("topic");
    o.requiredStr("key");
    o.strings("fields");
    o.optNum("min_matched");
    o.optNum("tolerance");
}

std::string labelCompare(const Opts& o)
{
    return fmt::format("compare {} in {} and {} by {}", o.str("topic"), fs::path(o.str("a")).filename().string(),
                       fs::path(o.str("b")).filename().string(), o.str("key"));
}

// The first path where a and b differ (numbers within `tol`), or "" when they agree.
std::string firstDifference(const YAML::Node& a, const YAML::Node& b, const std::string& path, double tol)
{
    if (a.Type() != b.Type()) return path + ": different kinds";
    if (a.IsScalar()) {
        if (a.Scalar() == b.Scalar()) return "";
        try {
            size_t ua = 0, ub = 0;
            const double x = std::stod(a.Scalar(), &ua), y = std::stod(b.Scalar(), &ub);
            if (ua == a.Scalar().size() && ub == b.Scalar().size() && std::abs(x - y) <= tol) return "";
        } catch (const std::exception&) {
        }
        return fmt::format("{}: {} vs {}", path, a.Scalar(), b.Scalar());
    }
    if (a.IsSequence()) {
        if (a.size() != b.size()) return fmt::format("{}.size: {} vs {}", path, a.size(), b.size());
        for (size_t i = 0; i < a.size(); ++i) {
            const std::string d = firstDifference(a[i], b[i], fmt::format("{}[{}]", path, i), tol);
            if (!d.empty()) return d;
        }
        return "";
    }
    if (a.IsMap()) {
        for (const auto& kv : a) {
            const std::string k = kv.first.Scalar();
            if (!b[k]) return path + "." + k + ": missing in b";
            const std::string d = firstDifference(kv.second, b[k], path.empty() ? k : path + "." + k, tol);
            if (!d.empty()) return d;
        }
    }
    return "";
}

// key value -> the chosen fields of each message on `topic`.
std::map<std::string, YAML::Node> readTopic(Context& ctx, const std::string& file, const std::string& topic,
                                             const std::string& key, const std::vector<std::string>& fields)
{
    const mcap::FileSummary summary = mcap::read(file);
    std::map<std::string, YAML::Node> out;
    mcap::read(file, [&](const mcap::Channel& c, const mcap::Message& m) {
        if (c.topic != topic) return;
        auto it = c.metadata.find("smx_type");
        std::string type = it != c.metadata.end() ? it->second : "";
        if (type.empty() && summary.schemas.count(c.schemaId)) type = summary.schemas.at(c.schemaId).name;
        const YAML::Node msg = ctx.schema.decode(type, m.data.data(), m.data.size());
        YAML::Node chosen(YAML::NodeType::Map);
        if (fields.empty()) {
            for (const auto& kv : msg) {
                if (kv.first.Scalar() != "header") chosen[kv.first.Scalar()] = kv.second;
            }
        } else {
            for (const std::string& f : fields) chosen[f] = msg[f];
        }
        out[msg[key].as<std::string>()] = chosen;
    });
    return out;
}

Outcome runCompare(Context& ctx, const Opts& o, Clock::time_point)
{
    const auto fields = o.strings("fields");
    const auto a = readTopic(ctx, o.path("a"), o.str("topic"), o.str("key"), fields);
    const auto b = readTopic(ctx, o.path("b"), o.str("topic"), o.str("key"), fields);
    const double tol = o.num("tolerance", 0);
    size_t matched = 0, differ = 0;
    std::string first;
    for (const auto& [k, v] : a) {
        auto it = b.find(k);
        if (it == b.end()) continue;
        ++matched;
        const std::string d = firstDifference(v, it->second, "", tol);
        if (d.empty()) continue;
        ++differ;
        if (first.empty()) first = fmt::format("{} {}: {}", o.str("key"), k, d);
    }
    const size_t minMatched = size_t(o.num("min_matched", 1));
    const std::string detail =
        fmt::format("{} in a, {} in b, {} by {} in both, {} differ", a.size(), b.size(), matched, o.str("key"), differ);
    if (differ) return {false, detail, "first difference: " + first};
    if (matched < minMatched) return {false, detail, fmt::format("expected at least {} in both", minMatched)};
    return {true, detail, ""};
}

}  // namespace

std::vector<StepKind> compareSteps()
{
    return {{"compare", {"a", "b", "topic", "key", "fields", "min_matched", "tolerance"}, 30, checkCompare, labelCompare, runCompare}};
}

}  // namespace smx::test
