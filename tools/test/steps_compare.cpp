// compare: the messages of one topic in two MCAP recordings (or of two topics: topic_b), matched by a
// key field (cloud_seq, header.seq), field by field or byte by byte; e.g. a live run's segments
// against those of the same clouds replayed, or clouds against their echo by another DDS vendor.
#include "steps.h"

#include <smx/mcap.h>
#include <smx/msg/types.h>

#include <smx/any_topic.h>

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
    o.str("topic_b");
    o.strings("fields");
    if (o.flag("bytes", false) && o.has("fields")) o.fail("fields", "bytes: true compares whole messages, not fields");
    if (o.flag("bytes", false) && o.has("tolerance")) o.fail("tolerance", "bytes: true compares bytes, without tolerance");
    o.optNum("min_matched");
    o.optNum("tolerance");
}

std::string labelCompare(const Opts& o)
{
    const std::string topics = o.has("topic_b") ? o.str("topic") + " and " + o.str("topic_b") : o.str("topic");
    return fmt::format("compare {} in {} and {} by {}{}", topics, fs::path(o.str("a")).filename().string(),
                       fs::path(o.str("b")).filename().string(), o.str("key"), o.flag("bytes", false) ? ", bytes" : "");
}

// A field of a decoded message by its path ("cloud_seq", "header.seq"); an undefined node when absent.
YAML::Node field(const YAML::Node& msg, const std::string& path)
{
    YAML::Node n;
    n.reset(msg);  // reset, not =: assigning a Node writes into the node it refers to
    size_t from = 0;
    for (;;) {
        const size_t dot = path.find('.', from);
        const std::string part = path.substr(from, dot == std::string::npos ? std::string::npos : dot - from);
        const YAML::Node& here = n;
        if (!here.IsMap() || !here[part]) return YAML::Node(YAML::NodeType::Undefined);
        const YAML::Node next = here[part];
        n.reset(next);
        if (dot == std::string::npos) return n;
        from = dot + 1;
    }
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

std::string channelType(const mcap::FileSummary& summary, const mcap::Channel& c)
{
    auto it = c.metadata.find("smx_type");
    if (it != c.metadata.end()) return it->second;
    return summary.schemas.count(c.schemaId) ? summary.schemas.at(c.schemaId).name : "";
}

// key value -> the chosen fields of each message on `topic`.
std::map<std::string, YAML::Node> readTopic(Context& ctx, const std::string& file, const std::string& topic,
                                             const std::string& key, const std::vector<std::string>& fields)
{
    const mcap::FileSummary summary = mcap::read(file);
    std::map<std::string, YAML::Node> out;
    mcap::read(file, [&](const mcap::Channel& c, const mcap::Message& m) {
        if (c.topic != topic) return;
        const YAML::Node msg = ctx.schema.decode(channelType(summary, c), m.data.data(), m.data.size());
        YAML::Node chosen(YAML::NodeType::Map);
        if (fields.empty()) {
            for (const auto& kv : msg) {
                if (kv.first.Scalar() != "header") chosen[kv.first.Scalar()] = kv.second;
            }
        } else {
            for (const std::string& f : fields) chosen[f] = field(msg, f);
        }
        const YAML::Node k = field(msg, key);
        if (!k || !k.IsScalar()) throw std::runtime_error(fmt::format("{}: {} has no field {}", file, topic, key));
        out[k.Scalar()] = chosen;
    });
    return out;
}

// key value -> the whole serialized message (CDR with its encapsulation) of each message on `topic`;
// keys of the header ("header.seq", "header.stamp_ns", "header.source") come from the deserialized
// message, others through the YAML decoding.
std::map<std::string, std::string> readBytes(Context& ctx, const std::string& file, const std::string& topic,
                                             const std::string& key)
{
    const mcap::FileSummary summary = mcap::read(file);
    std::map<std::string, std::string> out;
    mcap::read(file, [&](const mcap::Channel& c, const mcap::Message& m) {
        if (c.topic != topic) return;
        const std::string typeName = channelType(summary, c);
        std::string k;
        const msg::MessageType* type = msg::findType(typeName);
        if (type && key.rfind("header.", 0) == 0) {
            void* sample = type->create();
            const bool ok = Serializer(*type).deserialize(m.data.data(), m.data.size(), sample);
            const msg::Header& h = type->header(sample);
            if (key == "header.seq") k = std::to_string(h.seq());
            else if (key == "header.stamp_ns") k = std::to_string(h.stamp_ns());
            else if (key == "header.source") k = h.source();
            type->destroy(sample);
            if (!ok) throw std::runtime_error(fmt::format("{}: a message of {} does not deserialize as {}", file, topic, typeName));
            if (k.empty()) throw std::runtime_error(fmt::format("key {}: expected header.seq, header.stamp_ns or header.source", key));
        } else {
            const YAML::Node n = field(ctx.schema.decode(typeName, m.data.data(), m.data.size()), key);
            if (!n || !n.IsScalar()) throw std::runtime_error(fmt::format("{}: {} has no field {}", file, topic, key));
            k = n.Scalar();
        }
        out[k] = std::string(reinterpret_cast<const char*>(m.data.data()), m.data.size());
    });
    return out;
}

// The first byte where a and b differ, or "" when they are equal.
std::string firstByteDifference(const std::string& a, const std::string& b)
{
    if (a.size() != b.size()) return fmt::format("{} bytes vs {}", a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i] != b[i]) return fmt::format("byte {} of {}: 0x{:02x} vs 0x{:02x}", i, a.size(), uint8_t(a[i]), uint8_t(b[i]));
    }
    return "";
}

Outcome runCompareBytes(Context& ctx, const Opts& o)
{
    const std::string topicB = o.str("topic_b", o.str("topic"));
    const auto a = readBytes(ctx, o.path("a"), o.str("topic"), o.str("key"));
    const auto b = readBytes(ctx, o.path("b"), topicB, o.str("key"));
    size_t matched = 0, differ = 0, bytes = 0;
    std::string first;
    for (const auto& [k, v] : a) {
        auto it = b.find(k);
        if (it == b.end()) continue;
        ++matched;
        bytes += v.size();
        const std::string d = firstByteDifference(v, it->second);
        if (d.empty()) continue;
        ++differ;
        if (first.empty()) first = fmt::format("{} {}: {}", o.str("key"), k, d);
    }
    const size_t minMatched = size_t(o.num("min_matched", 1));
    const std::string detail = fmt::format("{} in a, {} in b, {} by {} in both ({} bytes each side), {} differ", a.size(),
                                           b.size(), matched, o.str("key"), bytes, differ);
    if (differ) return {false, detail, "first difference: " + first};
    if (matched < minMatched) return {false, detail, fmt::format("expected at least {} in both", minMatched)};
    return {true, detail, ""};
}

Outcome runCompare(Context& ctx, const Opts& o, Clock::time_point)
{
    if (o.flag("bytes", false)) return runCompareBytes(ctx, o);
    const auto fields = o.strings("fields");
    const auto a = readTopic(ctx, o.path("a"), o.str("topic"), o.str("key"), fields);
    const auto b = readTopic(ctx, o.path("b"), o.str("topic_b", o.str("topic")), o.str("key"), fields);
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
    return {{"compare", {"a", "b", "topic", "topic_b", "key", "bytes", "fields", "min_matched", "tolerance"}, 30, checkCompare, labelCompare, runCompare}};
}

}  // namespace smx::test
