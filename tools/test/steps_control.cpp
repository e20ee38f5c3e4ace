// Steps that act on the system: publish (inline YAML, a PCD file, an MCAP recording), set
// (dynamic properties) and swap (hot swap of a component), the last two as Control requests.
#include "steps.h"

#include <smx/any_topic.h>
#include <smx/control.h>

#include <smx/perception/pcl.h>
#include <smx/mcap.h>

#include <pcl/io/pcd_io.h>

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <thread>

namespace fs = std::filesystem;

namespace smx::test {
namespace {

// Counts the readers a writer has matched, and wakes who waits for more.
class Matched
{
  public:
    void set(int current)
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            count_ = current;
        }
        cv_.notify_all();
    }
    bool waitFor(Context& ctx, int n, Clock::time_point deadline, std::string* why)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        return waitUntil(ctx, lock, cv_, [&] { return count_ >= n; }, deadline, why);
    }
    int count() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return count_;
    }

  private:
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    int count_ = 0;
};

// A writer on a topic that waits for its subscribers first.
struct Publisher
{
    Publisher(Context& c, const std::string& t, const msg::MessageType& ty) : ctx(c), topic(t), type(ty)
    {
        writer = std::make_unique<AnyWriter>(ctx.client, topic, type, dds::kWriterProfile,
                                             [this](int current) { matched.set(current); });
    }
    ~Publisher() { writer.reset(); }
    // `subscribers` < 0: every reader of the topic discovered so far (this process's own included,
    // as discovery reports them), at least one.
    bool waitSubscribers(int subscribers, Clock::time_point deadline, std::string* why)
    {
        const int discovered = int(ctx.graph.topic(topic).readers.size());
        const int n = subscribers >= 0 ? subscribers : std::max({1, ctx.ownReaders[topic], discovered});
        if (matched.waitFor(ctx, n, deadline, why)) return true;
        if (why->empty()) *why = fmt::format("{}: {} of {} subscribers matched by the timeout", topic, matched.count(), n);
        return false;
    }
    Context& ctx;
    std::string topic;
    const msg::MessageType& type;
    Matched matched;
    std::unique_ptr<AnyWriter> writer;
};

struct Sample
{
    explicit Sample(const msg::MessageType& t) : type(t), p(t.create()) {}
    ~Sample() { type.destroy(p); }
    const msg::MessageType& type;
    void* p;
};

void pace(double rateHz, int i, Clock::time_point start)
{
    if (rateHz <= 0) return;
    std::this_thread::sleep_until(start + std::chrono::microseconds(int64_t(i * 1e6 / rateHz)));
}

// ---- publish -------------------------------------------------------------------------------------

void checkPublish(const Opts& o, Vars&)
{
    const int forms = int(o.has("data")) + int(o.has("pcd")) + int(o.has("mcap"));
    if (forms != 1) o.fail("data", "give one of `data:` (with topic and type), `pcd:` (with topic) and `mcap:`");
    if (o.has("mcap")) {
        for (const char* k : {"topic", "type", "count", "rate_hz"}) {
            if (o.has(k)) o.fail(k, "not with `mcap:` (its topics and timing are recorded; `topics:`, `rate:`)");
        }
        o.path("mcap"); // may be written by an earlier step, so it need not exist yet
        o.strings("topics");
        if (o.optNum("rate") && *o.optNum("rate") <= 0) o.fail("rate", "must be positive");
        o.optNum("subscribers");
        return;
    }
    o.requiredStr("topic");
    const std::string type = o.has("pcd") ? o.str("type", "PointCloud") : o.requiredStr("type");
    const msg::MessageType* t = msg::findType(type);
    if (!t) o.fail("type", fmt::format("unknown message type '{}'", type));
    if (o.has("pcd") && type != "PointCloud" && type != "LabeledPointCloud" && t->name != "smx::msg::PointCloud" &&
        t->name != "smx::msg::LabeledPointCloud") {
        o.fail("type", "a PCD file is published as PointCloud or LabeledPointCloud");
    }
    if (o.has("data")) {
        if (!o.get("data").IsMap()) o.fail("data", "expected the message as a map");
        o.tree("data");
    }
    if (o.optNum("count") && *o.optNum("count") < 1) o.fail("count", "must be at least 1");
    o.optNum("rate_hz");
    o.optNum("subscribers");
    o.str("frame_id");
}

std::string labelPublish(const Opts& o)
{
    if (o.has("mcap")) return "publish " + fs::path(o.str("mcap")).filename().string();
    const int n = int(o.num("count", 1));
    return fmt::format("publish {}{} on {}", n > 1 ? std::to_string(n) + " x " : "",
                       o.has("pcd") ? fs::path(o.str("pcd")).filename().string() : o.str("type"), o.str("topic"));
}

// Fills in what a script leaves out of a header: source, sequence number, stamp.
void completeHeader(const msg::MessageType& type, void* sample, uint64_t seq)
{
    msg::Header& h = type.mutableHeader(sample);
    if (h.source().empty()) h.source("smx_test");
    h.seq(seq);
    if (h.stamp_ns() == 0) h.stamp_ns(msg::nowNs());
}

Outcome publishMcap(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    const std::string file = o.path("mcap");
    mcap::FileSummary summary;
    try {
        summary = mcap::read(file);
    } catch (const mcap::McapError& e) {
        return {false, "", e.what()};
    }
    const auto only = o.strings("topics");
    struct Channel
    {
        std::unique_ptr<Publisher> pub;
        std::unique_ptr<Serializer> serializer;
        std::unique_ptr<Sample> sample;
        uint64_t published = 0;
    };
    std::map<uint16_t, Channel> channels;
    for (const auto& [id, c] : summary.channels) {
        if (!only.empty() && std::find(only.begin(), only.end(), c.topic) == only.end()) continue;
        auto it = c.metadata.find("smx_type");
        const msg::MessageType* type = msg::findType(it != c.metadata.end() ? it->second : "");
        if (!type && summary.schemas.count(c.schemaId)) type = msg::findType(summary.schemas.at(c.schemaId).name);
        if (!type) return {false, "", fmt::format("{}: channel {} is not an smx message", file, c.topic)};
        Channel& ch = channels[id];
        ch.pub = std::make_unique<Publisher>(ctx, c.topic, *type);
        ch.serializer = std::make_unique<Serializer>(*type);
        ch.sample = std::make_unique<Sample>(*type);
    }
    for (const std::string& t : only) {
        bool found = false;
        for (const auto& [id, c] : summary.channels) found = found || c.topic == t;
        if (!found) return {false, "", fmt::format("{} has no topic '{}'", file, t)};
    }
    std::string why;
    for (auto& [id, ch] : channels) {
        if (!ch.pub->waitSubscribers(int(o.num("subscribers", -1)), deadline, &why)) return {false, "", why};
    }
    const double rate = o.num("rate", 1.0);
    uint64_t firstLog = 0;
    bool first = true;
    const auto start = Clock::now();
    std::string error;
    mcap::read(file, [&](const mcap::Channel& c, const mcap::Message& m) {
        auto it = channels.find(c.id);
        if (it == channels.end() || !error.empty()) return;
        if (first) firstLog = m.logTime, first = false;
        // The recorded timing, scaled by `rate`.
        std::this_thread::sleep_until(start + std::chrono::nanoseconds(int64_t(double(m.logTime - firstLog) / rate)));
        Channel& ch = it->second;
        if (!ch.serializer->deserialize(m.data.data(), m.data.size(), ch.sample->p)) {
            error = fmt::format("message {} on {} does not deserialize", m.sequence, c.topic);
            return;
        }
        ch.pub->writer->write(ch.sample->p); // the header as recorded
        ++ch.published;
    });
    std::string detail;
    uint64_t total = 0;
    for (auto& [id, ch] : channels) {
        total += ch.published;
        detail += fmt::format("{}{} {}", detail.empty() ? "" : ", ", ch.pub->topic, ch.published);
        // Reliable delivery of what was written before the writer goes away.
        ch.pub->writer->waitAcknowledged(std::chrono::seconds(5));
    }
    detail = fmt::format("{} messages ({}) in {:.2f} s", total, detail, secondsSince(start));
    return {error.empty(), detail, error};
}

Outcome runPublish(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    if (o.has("mcap")) return publishMcap(ctx, o, deadline);
    const std::string topic = o.str("topic");
    const msg::MessageType& type = *msg::findType(o.has("pcd") ? o.str("type", "PointCloud") : o.str("type"));
    Sample sample(type);
    try {
        if (o.has("data")) {
            msgyaml::fromYaml(ctx.schema, type, o.tree("data"), sample.p);
        } else {
            const std::string file = o.path("pcd");
            pcl::PointCloud<pcl::PointXYZRGBA> cloud;
            if (pcl::io::loadPCDFile(file, cloud) != 0) return {false, "", "cannot read PCD file " + file};
            if (type.name == "smx::msg::PointCloud") {
                perception::fromPcl(cloud, *static_cast<msg::PointCloud*>(sample.p));
            } else {
                perception::fromPcl(cloud, std::vector<uint32_t>(cloud.size(), 0),
                                 *static_cast<msg::LabeledPointCloud*>(sample.p));
            }
            type.mutableHeader(sample.p).frame_id(o.str("frame_id", "camera"));
        }
    } catch (const std::exception& e) {
        return {false, "", e.what()};
    }
    Publisher pub(ctx, topic, type);
    std::string why;
    if (!pub.waitSubscribers(int(o.num("subscribers", -1)), deadline, &why)) return {false, "", why};
    const int count = int(o.num("count", 1));
    const double rate = o.num("rate_hz", 10);
    const uint64_t firstSeq = type.header(sample.p).seq() ? type.header(sample.p).seq() : 1;
    const auto start = Clock::now();
    for (int i = 0; i < count; ++i) {
        pace(rate, i, start);
        completeHeader(type, sample.p, firstSeq + uint64_t(i));
        if (i > 0) type.mutableHeader(sample.p).stamp_ns(msg::nowNs());
        pub.writer->write(sample.p);
    }
    pub.writer->waitAcknowledged(std::chrono::seconds(5));
    return {true, fmt::format("{} message(s) to {} subscriber(s)", count, pub.matched.count()), ""};
}

// ---- set and swap --------------------------------------------------------------------------------

void checkReplyExpectation(const Opts& o)
{
    const std::string e = o.str("expect", "ok");
    if (e != "ok" && e != "error") o.fail("expect", "expected ok or error");
    o.tree("message");
}

void checkSet(const Opts& o, Vars&)
{
    o.requiredStr("component");
    if (!o.has("properties") || !o.get("properties").IsMap() || o.get("properties").size() == 0) {
        o.fail("properties", "expected a map of property: value");
    }
    o.tree("properties");
    checkReplyExpectation(o);
}

void checkSwap(const Opts& o, Vars&)
{
    o.requiredStr("component");
    o.str("type");
    o.path("library");
    checkReplyExpectation(o);
}

std::string labelSet(const Opts& o)
{
    std::string s;
    for (const auto& kv : o.get("properties")) s += (s.empty() ? "" : " ") + kv.first.Scalar() + "=" + (kv.second.IsScalar() ? kv.second.Scalar() : "...");
    return fmt::format("set {} {}{}", o.str("component"), s, o.str("expect", "ok") == "error" ? " (expect error)" : "");
}

std::string labelSwap(const Opts& o)
{
    std::string to = o.has("library") ? fs::path(o.str("library")).filename().string() : "";
    if (o.has("type")) to = o.str("type") + (to.empty() ? "" : " from " + to);
    return fmt::format("swap {}{}{}", o.str("component"), to.empty() ? "" : " to " + to,
                       o.str("expect", "ok") == "error" ? " (expect error)" : "");
}

Outcome control(Context& ctx, const Opts& o, Clock::time_point deadline, msg::Control c)
{
    c.target(o.str("component"));
    const double timeout = std::max(0.1, std::chrono::duration<double>(deadline - Clock::now()).count());
    const std::optional<msg::ControlReply> reply = controlRequest(ctx.client, c, timeout);
    if (!reply) return {false, "", fmt::format("no host running '{}' answered", o.str("component"))};
    std::map<std::string, std::string> results = {{"ok", reply->ok() ? "true" : "false"}, {"message", reply->message()}};
    std::string values;
    // The reply's values (swap: start_ms, old_build_id, new_build_id), read through the IDL.
    const YAML::Node y = msgyaml::toYaml(ctx.schema, msg::typeOf<msg::ControlReply>(), &*reply);
    for (const YAML::Node& kv : y["values"]) {
        results[kv["key"].as<std::string>()] = kv["value"].as<std::string>();
        values += fmt::format(", {} {}", kv["key"].as<std::string>(), kv["value"].as<std::string>());
    }
    if (o.has("as")) ctx.vars.results[o.str("as")] = results;
    const std::string detail = fmt::format("{}: {}{}", reply->ok() ? "ok" : "error", reply->message(), values);
    const bool wantOk = o.str("expect", "ok") == "ok";
    if (reply->ok() != wantOk) return {false, detail, fmt::format("expected {}", wantOk ? "ok" : "an error")};
    if (o.has("message")) {
        std::string why;
        if (!msgyaml::matches(YAML::Node(reply->message()), o.tree("message"), "message", &why)) return {false, detail, why};
    }
    return {true, detail, ""};
}

Outcome runSet(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    msg::Control c;
    c.command("set");
    for (const auto& kv : o.tree("properties")) {
        msg::KeyValue a;
        a.key(kv.first.Scalar());
        if (kv.second.IsScalar()) {
            a.value(kv.second.Scalar());
        } else {
            YAML::Emitter e;
            e << YAML::Flow << kv.second;
            a.value(e.c_str());
        }
        c.args().push_back(a);
    }
    return control(ctx, o, deadline, c);
}

Outcome runSwap(Context& ctx, const Opts& o, Clock::time_point deadline)
{
    msg::Control c;
    c.command("swap");
    for (const char* k : {"type", "library"}) {
        if (!o.has(k)) continue;
        msg::KeyValue a;
        a.key(k);
        a.value(std::string(k) == "library" ? fs::absolute(o.path(k)).string() : o.str(k));
        c.args().push_back(a);
    }
    return control(ctx, o, deadline, c);
}

}  // namespace

std::vector<StepKind> controlSteps()
{
    return {
        {"publish",
         {"topic", "type", "data", "pcd", "frame_id", "mcap", "topics", "rate", "count", "rate_hz", "subscribers"},
         30,
         checkPublish,
         labelPublish,
         runPublish},
        {"set", {"component", "properties", "expect", "message"}, 10, checkSet, labelSet, runSet},
        {"swap", {"component", "type", "library", "expect", "message"}, 30, checkSwap, labelSwap, runSwap},
    };
}

const StepKind* findStepKind(const std::string& name)
{
    static const std::vector<StepKind> all = [] {
        std::vector<StepKind> v = processSteps();
        for (auto* more : {&flowSteps, &controlSteps, &compareSteps}) {
            auto k = more();
            v.insert(v.end(), k.begin(), k.end());
        }
        return v;
    }();
    for (const StepKind& k : all) {
        if (k.name == name) return &k;
    }
    return nullptr;
}

std::vector<std::string> stepKindNames()
{
    return {"launch", "wait", "watch", "expect", "publish", "set", "swap", "kill", "record", "stop", "run", "compare"};
}

}  // namespace smx::test
