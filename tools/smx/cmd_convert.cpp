// smx convert in.mcap -o out.mcap --foxglove: a copy of a recording with the Foxglove view channels
// (smx_foxglove) added beside its smx channels. Every schema, channel and message of the input is
// copied as it is, in file order, each cloud, image or pose message followed by its view. Channels that
// already have a view (an earlier convert, or `smx record`) get no second one. The output is written
// to "<out>.partial" and renamed when complete; an existing output is refused unless --force.
#include "common.h"

#include <smx/foxglove.h>
#include <smx/mcap.h>

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>

namespace smx::cli {
namespace {

struct ConvertOptions
{
    std::string in;
    std::string out;
    bool foxglove = false;
    bool force = false;
};

// The smx type of a channel: its smx_type metadata, else its schema's name.
std::string smxTypeOf(const mcap::FileSummary& s, const mcap::Channel& c)
{
    auto it = c.metadata.find("smx_type");
    if (it != c.metadata.end()) return it->second;
    auto schema = s.schemas.find(c.schemaId);
    return schema != s.schemas.end() ? schema->second.name : "";
}

int convert(const ConvertOptions& o)
{
    namespace fs = std::filesystem;
    const std::string cmd = "smx convert";
    if (!o.foxglove) {
        std::cerr << cmd << ": name the conversion: --foxglove (the only one so far)\n";
        return kBadInput;
    }
    std::error_code ec;
    if (!fs::exists(o.in, ec)) {
        std::cerr << fmt::format("{}: {}: no such file\n", cmd, o.in);
        return kBadInput;
    }
    if (fs::exists(o.out, ec)) {
        if (fs::equivalent(o.in, o.out, ec)) {
            std::cerr << fmt::format("{}: {}: the output is the input; write to another file\n", cmd, o.out);
            return kBadInput;
        }
        if (!o.force) {
            std::cerr << fmt::format("{}: {}: exists; --force to overwrite it\n", cmd, o.out);
            return kBadInput;
        }
    }
    // First pass: the whole input checked (records, CRCs) and its schemas and channels.
    mcap::FileSummary s;
    try {
        s = mcap::read(o.in);
    } catch (const mcap::McapError& e) {
        std::cerr << cmd << ": " << e.what() << "\n";
        return kBadInput;
    }
    std::set<std::string> viewed; // smx topics that have a view channel already
    for (const auto& [id, c] : s.channels) {
        auto schema = s.schemas.find(c.schemaId);
        if (!foxglove::isViewChannel(c, schema != s.schemas.end() ? schema->second.name : "")) continue;
        auto of = c.metadata.find(foxglove::kViewOfKey);
        const std::string suffix = foxglove::kViewTopicSuffix;
        viewed.insert(of != c.metadata.end()
                          ? of->second
                          : c.topic.substr(0, c.topic.size() - std::min(c.topic.size(), suffix.size())));
    }
    const std::string partial = o.out + ".partial";
    uint64_t copied = 0, views = 0, viewBytes = 0, dropped = 0;
    std::map<std::string, uint64_t> failures; // smx topic -> messages without a view
    try {
        mcap::WriterOptions wo;
        wo.profile = s.profile;
        mcap::Writer w(partial, wo);
        std::map<uint16_t, uint16_t> schemaIds, channelIds, viewIds; // input id -> output id
        for (const auto& [id, schema] : s.schemas)
            schemaIds[id] = w.addSchema(schema.name, schema.encoding, schema.data);
        std::map<uint16_t, std::string> types; // input channel -> the smx type of its view
        for (const auto& [id, c] : s.channels) {
            if (c.schemaId != 0 && !schemaIds.count(c.schemaId))
                throw mcap::McapError(
                    fmt::format("{}: channel {} ({}) refers to schema {}, which the file does not have", o.in, c.id,
                                c.topic, c.schemaId));
            channelIds[id] =
                w.addChannel(c.schemaId ? schemaIds[c.schemaId] : 0, c.topic, c.messageEncoding, c.metadata);
        }
        foxglove::ViewChannels added(w);
        for (const auto& [id, c] : s.channels) {
            const std::string type = smxTypeOf(s, c);
            if (c.messageEncoding != "cdr" || viewed.count(c.topic) || foxglove::viewSchemaName(type).empty()) continue;
            viewIds[id] = *added.add(c.topic, type);
            types[id] = type;
            std::cout << fmt::format("{}: {} ({}): its Foxglove view on {} ({})\n", cmd, c.topic, type,
                                     foxglove::viewTopic(c.topic), foxglove::viewSchemaName(type));
        }
        mcap::read(o.in, [&](const mcap::Channel& c, const mcap::Message& m) {
            w.write(channelIds.at(c.id), m.sequence, m.logTime, m.publishTime, m.data.data(), m.data.size());
            ++copied;
            auto v = viewIds.find(c.id);
            if (v == viewIds.end()) return;
            try {
                foxglove::CloudCounts counts;
                const std::vector<uint8_t> view = foxglove::convert(types[c.id], m.data.data(), m.data.size(), &counts);
                w.write(v->second, m.sequence, m.logTime, m.publishTime, view.data(), view.size());
                ++views;
                viewBytes += view.size();
                dropped += counts.dropped;
            } catch (const foxglove::ConvertError& e) {
                if (failures[c.topic]++ == 0)
                    std::cerr << fmt::format("{}: {}: {} message {}: no Foxglove view: {}\n", cmd, o.in, c.topic,
                                             m.sequence, e.what());
            }
        });
        w.close();
    } catch (const mcap::McapError& e) {
        std::cerr << cmd << ": " << e.what() << "\n";
        fs::remove(partial, ec);
        return kFailure;
    }
    fs::rename(partial, o.out, ec);
    if (ec) {
        std::cerr << fmt::format("{}: {}: cannot rename {} to it: {}\n", cmd, o.out, partial, ec.message());
        fs::remove(partial, ec);
        return kFailure;
    }
    std::cout << fmt::format("{}: {} messages copied, {} Foxglove view messages added ({:.1f} MB; {} NaN points "
                             "dropped from clouds), into {}\n",
                             cmd, copied, views, double(viewBytes) / 1e6, dropped, o.out);
    for (const auto& [topic, n] : failures)
        std::cout << fmt::format("  {:<32} {} message(s) without a view (see above)\n", topic, n);
    if (views == 0 && failures.empty())
        std::cout << cmd << ": no cloud, image or pose channel without a view in " << o.in << "\n";
    return kOk;
}

} // namespace

void addConvert(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("convert", "Copy an MCAP recording, adding channels for other viewers (--foxglove)");
    static ConvertOptions o;
    cmd->add_option("in", o.in, "MCAP file (from smx record)")->required();
    cmd->add_option("-o,--out", o.out, "MCAP file to write")->required();
    cmd->add_flag("--foxglove", o.foxglove,
                  "add the Foxglove views: <topic>/foxglove as foxglove::PointCloud, RawImage, PoseInFrame");
    cmd->add_flag("--force", o.force, "overwrite the output file");
    cmd->callback([&status] { status = convert(o); });
}

} // namespace smx::cli
