// smx replay: the messages of an MCAP file written by `smx record`, published again on their topics
// with their headers as recorded and the recorded timing (scaled by --rate), optionally in a loop.
// The Foxglove view channels (smx_foxglove: "<topic>/foxglove", foxglove:: schemas) are not published.
#include "common.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/foxglove.h>
#include <smx/mcap.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <thread>

namespace smx::cli {
namespace {

struct ReplayOptions
{
    std::string file;
    double rate = 1.0;
    bool loop = false;
    std::vector<std::string> topics; // empty: all
    std::optional<int> domain;
    double waitSubscribers = 1.0;    // s to let subscribers match before the first message
};

struct Output
{
    const msg::MessageType* type = nullptr;
    std::unique_ptr<Serializer> serializer;
    std::unique_ptr<AnyWriter> writer;
    void* sample = nullptr;
    uint64_t published = 0;
};

int replay(const ReplayOptions& o)
{
    // A first pass checks the whole file (CRCs, records) before anything is published.
    mcap::FileSummary summary;
    try {
        summary = mcap::read(o.file);
    } catch (const mcap::McapError& e) {
        std::cerr << "smx replay: " << e.what() << "\n";
        return kBadInput;
    }
    const std::set<std::string> only(o.topics.begin(), o.topics.end());
    const int domain = dds::resolveDomain(o.domain, std::nullopt);
    Client client(domain);
    std::map<uint16_t, Output> outputs; // by channel id
    size_t views = 0;
    for (const auto& [id, c] : summary.channels) {
        const auto schema = summary.schemas.find(c.schemaId);
        if (foxglove::isViewChannel(c, schema != summary.schemas.end() ? schema->second.name : "")) {
            if (only.count(c.topic)) {
                std::cerr << fmt::format("smx replay: {}: '{}' is a Foxglove view of {}, for viewing only: not replayed\n",
                                         o.file, c.topic,
                                         c.metadata.count(foxglove::kViewOfKey) ? c.metadata.at(foxglove::kViewOfKey)
                                                                                : "an smx topic");
                return kBadInput;
            }
            ++views;
            continue;
        }
        if (!only.empty() && !only.count(c.topic)) continue;
        auto it = c.metadata.find("smx_type");
        const msg::MessageType* type = msg::findType(it != c.metadata.end() ? it->second : "");
        if (!type && summary.schemas.count(c.schemaId)) type = msg::findType(summary.schemas.at(c.schemaId).name);
        if (!type || c.messageEncoding != "cdr") {
            std::cerr << fmt::format("smx replay: {}: channel {} ({}): not an smx message in CDR; skipped\n", o.file,
                                     c.topic, c.messageEncoding);
            continue;
        }
        Output& out = outputs[id];
        out.type = type;
        out.serializer = std::make_unique<Serializer>(*type);
        out.writer = std::make_unique<AnyWriter>(client, c.topic, *type, dds::kWriterProfile);
        out.sample = type->create();
    }
    for (const std::string& t : only) {
        bool found = false;
        for (const auto& [id, c] : summary.channels) found = found || c.topic == t;
        if (!found) {
            std::cerr << fmt::format("smx replay: {} has no topic '{}'\n", o.file, t);
            return kBadInput;
        }
    }
    std::cout << fmt::format("smx replay: {} messages on {} topic(s) from {} on domain {}, rate {}x{}{}\n",
                             summary.messages, outputs.size(), o.file, domain, o.rate, o.loop ? ", looping" : "",
                             views ? fmt::format(" ({} Foxglove view channel(s) not replayed)", views) : "")
              << std::flush;
    if (stopSignalWithin(o.waitSubscribers)) return kOk;
    bool stop = false;
    int passes = 0;
    do {
        ++passes;
        uint64_t firstLog = 0;
        bool first = true;
        const auto start = std::chrono::steady_clock::now();
        try {
            mcap::read(o.file, [&](const mcap::Channel& c, const mcap::Message& m) {
                if (stop) return;
                auto it = outputs.find(c.id);
                if (it == outputs.end()) return;
                if (first) firstLog = m.logTime, first = false;
                // The recorded timing: each message when its log time comes, scaled by --rate.
                const double due = double(m.logTime - firstLog) * 1e-9 / o.rate;
                const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                if (due > now && stopSignalWithin(due - now)) {
                    stop = true;
                    return;
                }
                Output& out = it->second;
                if (!out.serializer->deserialize(m.data.data(), m.data.size(), out.sample)) {
                    std::cerr << fmt::format("smx replay: {}: message {} on {} does not deserialize as {}; skipped\n",
                                             o.file, m.sequence, c.topic, out.type->name);
                    return;
                }
                out.writer->write(out.sample); // the header as recorded
                ++out.published;
            });
        } catch (const mcap::McapError& e) {
            std::cerr << "smx replay: " << e.what() << "\n";
            return kFailure;
        }
    } while (o.loop && !stop);
    uint64_t total = 0;
    for (auto& [id, out] : outputs) {
        total += out.published;
        out.writer.reset();
        out.type->destroy(out.sample);
    }
    std::cout << fmt::format("smx replay: published {} messages in {} pass(es)\n", total, passes);
    return kOk;
}

} // namespace

void addReplay(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("replay", "Publish the messages of an MCAP file again, with their timing and headers");
    static ReplayOptions o;
    cmd->add_option("file", o.file, "MCAP file (from smx record)")->required();
    cmd->add_option("--rate", o.rate, "speed factor")->default_val(1.0)->check(CLI::Range(0.001, 1000.0));
    cmd->add_flag("--loop", o.loop, "start again at the end, until Ctrl-C");
    cmd->add_option("--topics", o.topics, "only these topics");
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_option("--wait-subscribers", o.waitSubscribers, "seconds before the first message, for subscribers to match")
        ->default_val(1.0)
        ->check(CLI::Range(0.0, 600.0));
    cmd->callback([&status] { status = replay(o); });
}

} // namespace smx::cli
