// smx topic list | echo | hz: any participant on the domain, no scenario file needed.
#include "common.h"

#include <smx/any_topic.h>
#include <smx/client.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <condition_variable>
#include <csignal>
#include <sstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>

namespace smx::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct TopicOptions
{
    std::string topic;
    std::optional<int> domain;
    double wait = 5.0;
    double window = 1.0;
    int count = 0;
    bool full = false;
};


// Finds the topic's smx type from a discovered writer; prints the reason and returns null if none.
const msg::MessageType* resolveType(Discovery& d, const TopicOptions& o, int domain)
{
    auto typeName = d.writerType(o.topic, std::chrono::milliseconds(int(o.wait * 1000)));
    if (!typeName) {
        std::cerr << fmt::format("smx topic: no publisher of '{}' on domain {} within {:.1f} s\n", o.topic, domain,
                                 o.wait);
        return nullptr;
    }
    const msg::MessageType* type = msg::findType(*typeName);
    if (!type) std::cerr << fmt::format("smx topic: '{}' carries {}, which is not an smx type\n", o.topic, *typeName);
    return type;
}

// A participant on the chosen domain that follows discovery.
struct Session
{
    explicit Session(const TopicOptions& o)
        : domain(dds::resolveDomain(o.domain, std::nullopt)), client(domain, ClientOptions::withDiscovery()),
          discovery(client.discovery())
    {
    }
    int domain;
    Client client;
    Discovery& discovery;
};

int list(const TopicOptions& o)
{
    Session session(o);
    stopSignalWithin(o.wait);
    for (const auto& [name, t] : session.discovery.topics()) {
        if (t.writers.empty() && t.readers.empty()) continue;
        std::string types;
        for (const std::string& ty : t.types) types += (types.empty() ? "" : " | ") + ty;
        std::cout << fmt::format("{:<36} {:<32} {} writers, {} readers\n", name, types, t.writers.size(),
                                 t.readers.size());
    }
    return kOk;
}

int echo(const TopicOptions& o)
{
    Session session(o);
    const msg::MessageType* type = resolveType(session.discovery, o, session.domain);
    if (!type) return kFailure;
    std::mutex m;
    int received = 0;
    AnyReader reader(session.client, o.topic, *type, [&](const void* sample) {
        std::lock_guard<std::mutex> lock(m);
        if (o.count > 0 && received >= o.count) return;
        std::cout << type->summary(sample, o.full) << std::endl;
        if (o.full) std::cout << "---" << std::endl;
        ++received;
    });
    while (!stopSignalWithin(0.05)) {
        std::lock_guard<std::mutex> lock(m);
        if (o.count > 0 && received >= o.count) break;
    }
    return kOk;
}

// Per window: what arrived, and what the publishers sent (from header sequence numbers).
struct Window
{
    uint64_t received = 0;
    uint64_t drops = 0;
    uint64_t sent = 0;
    double latencyMs = 0;
    double bytes = 0; // serialized (CDR) size of what arrived
};

std::string bytes(double b)
{
    if (b >= 1e6) return fmt::format("{:.2f} MB", b / 1e6);
    if (b >= 1e3) return fmt::format("{:.2f} kB", b / 1e3);
    return fmt::format("{:.0f} B", b);
}

// Reports every window until stopped (or --count reports): `hz` the rates and latency, `bw` the
// bytes per second received and sent (sent: the publishers' messages at the mean size received).
int rates(const TopicOptions& o, bool bandwidth)
{
    Session session(o);
    const msg::MessageType* type = resolveType(session.discovery, o, session.domain);
    if (!type) return kFailure;
    const Serializer sizes(*type);
    std::mutex m;
    Window w;
    uint64_t totalDrops = 0;
    std::map<std::string, uint64_t> lastSeq;
    AnyReader reader(session.client, o.topic, *type, [&](const void* sample) {
        const msg::Header& h = type->header(sample);
        const double size = bandwidth ? double(sizes.size(sample)) : 0.0;
        std::lock_guard<std::mutex> lock(m);
        ++w.received;
        w.latencyMs += (msg::nowNs() - h.stamp_ns()) * 1e-6;
        w.bytes += size;
        auto [it, first] = lastSeq.try_emplace(h.source(), h.seq());
        if (first) {
            w.sent += 1;
        } else if (h.seq() > it->second) {
            w.sent += h.seq() - it->second;
            w.drops += h.seq() - it->second - 1;
            it->second = h.seq();
        }
    });
    std::cout << fmt::format("smx topic {} {} ({}), window {:.1f} s, Ctrl-C to stop", bandwidth ? "bw" : "hz", o.topic,
                             type->name, o.window)
              << std::endl;
    int reports = 0;
    auto windowStart = Clock::now();
    while (!stopSignalWithin(o.window)) {
        Window cur;
        {
            std::lock_guard<std::mutex> lock(m);
            cur = w;
            w = Window{};
        }
        const auto now = Clock::now();
        const double dt = std::chrono::duration<double>(now - windowStart).count();
        windowStart = now;
        totalDrops += cur.drops;
        if (bandwidth) {
            const double mean = cur.received ? cur.bytes / double(cur.received) : 0.0;
            std::cout << fmt::format("{}: received {}/s ({:.1f} msgs/s, {} each), sent {}/s ({:.1f} msgs/s), {} dropped "
                                     "({} total)",
                                     o.topic, bytes(cur.bytes / dt), cur.received / dt, bytes(mean),
                                     bytes(mean * double(cur.sent) / dt), cur.sent / dt, cur.drops, totalDrops);
        } else {
            std::cout << fmt::format("{}: rate {:.1f} Hz, sent {:.1f} Hz, {} received, {} dropped ({} total), latency "
                                     "{:.2f} ms",
                                     o.topic, cur.received / dt, cur.sent / dt, cur.received, cur.drops, totalDrops,
                                     cur.received ? cur.latencyMs / cur.received : 0.0);
        }
        std::cout << std::endl;
        if (o.count > 0 && ++reports >= o.count) break;
    }
    return kOk;
}

}  // namespace

void addTopic(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("topic", "Topics on the DDS domain");
    cmd->require_subcommand(1);
    static TopicOptions o;
    auto addDomain = [](CLI::App* c) {
        c->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    };
    auto* l = cmd->add_subcommand("list", "Topics with their types, writers and readers");
    addDomain(l);
    l->add_option("--wait", o.wait, "seconds of discovery before listing")->default_val(2.0);
    l->callback([&status] { status = list(o); });

    auto* e = cmd->add_subcommand("echo", "Print a one-line summary of every message");
    e->add_option("topic", o.topic, "topic name")->required();
    addDomain(e);
    e->add_flag("--full", o.full, "print every field (YAML-like)");
    e->add_option("--count", o.count, "stop after this many messages (0: never)");
    e->add_option("--wait", o.wait, "seconds to wait for a publisher")->default_val(5.0);
    e->callback([&status] { status = echo(o); });

    // hz and bw: the same report loop (rates), of messages or of bytes.
    auto addRates = [&](const char* name, const char* description, bool bandwidth) {
        auto* r = cmd->add_subcommand(name, description);
        r->add_option("topic", o.topic, "topic name")->required();
        addDomain(r);
        r->add_option("--window", o.window, "seconds per report")->default_val(1.0)->check(CLI::Range(0.05, 3600.0));
        r->add_option("--count", o.count, "stop after this many reports (0: never)");
        r->add_option("--wait", o.wait, "seconds to wait for a publisher")->default_val(5.0);
        r->callback([&status, bandwidth] { status = rates(o, bandwidth); });
    };
    addRates("hz", "Rate received and sent, drops from header sequence numbers", false);
    addRates("bw", "Bandwidth received (serialized size) and sent (from header sequence numbers)", true);
}

}  // namespace smx::cli
