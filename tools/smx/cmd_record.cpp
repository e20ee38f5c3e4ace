// smx record: topics of the domain into an MCAP file (smx_mcap), each message as its CDR bytes
// (encoding "cdr", with the 4-byte encapsulation header as on the wire) under a schema carrying the
// IDL of all smx messages (encoding "omgidl"), so that MCAP tools can list and decode it. Beside each
// cloud, image and pose topic, unless --no-foxglove: its Foxglove view (smx_foxglove), on
// "<topic>/foxglove", which Foxglove's 3D and image panels draw.
#include "common.h"

#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/msg/types.h>

#include <smx/foxglove.h>
#include <smx/idl_text.h>
#include <smx/mcap.h>

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>

namespace smx::cli {

namespace {

struct RecordOptions
{
    std::string out = "run.mcap";
    std::vector<std::string> topics;
    bool all = false;
    std::optional<int> domain;
    double duration = 0; // s; 0: until Ctrl-C
    bool foxglove = true; // the Foxglove view channels too
};


struct Recorder
{
    std::mutex mutex;
    mcap::Writer writer;
    foxglove::ViewChannels views{writer};
    std::map<std::string, uint16_t> schemas; // type -> schema id
    uint64_t bytes = 0;
    std::map<std::string, uint64_t> counts;  // topic -> messages
    uint64_t viewBytes = 0;
    std::map<std::string, uint64_t> viewCounts;   // view topic -> messages
    std::map<std::string, uint64_t> viewFailures; // smx topic -> messages without a view (bad sizes)
    std::string failure;                     // the write that failed (disk full): recording stops
    explicit Recorder(const std::string& path) : writer(path) {}
};

struct TopicRecording
{
    std::unique_ptr<Serializer> serializer;
    std::unique_ptr<AnyReader> reader;
};

int record(const RecordOptions& o)
{
    if (o.topics.empty() && !o.all) {
        std::cerr << "smx record: name the topics to record, or --all\n";
        return kBadInput;
    }
    const int domain = dds::resolveDomain(o.domain, std::nullopt);
    // Over a file size limit, write() fails with EFBIG (handled as a full disk) instead of a signal.
    std::signal(SIGXFSZ, SIG_IGN);
    std::unique_ptr<Recorder> rec;
    try {
        rec = std::make_unique<Recorder>(o.out);
    } catch (const mcap::McapError& e) {
        std::cerr << "smx record: " << e.what() << "\n";
        return kFailure;
    }
    Client client(domain, ClientOptions::withDiscovery());
    Discovery& discovery = client.discovery();
    std::map<std::string, TopicRecording> recording;
    const std::set<std::string> wanted(o.topics.begin(), o.topics.end());
    std::set<std::string> warned;
    std::cout << fmt::format("smx record: {} on domain {} into {}{}\n", o.all ? "every smx topic" : fmt::format("{} topic(s)", wanted.size()),
                             domain, o.out, o.duration > 0 ? fmt::format(" for {:.1f} s", o.duration) : ", Ctrl-C to stop")
              << std::flush;
    const auto t0 = std::chrono::steady_clock::now();
    for (;;) {
        // Topics are taken up as their publishers appear.
        for (const auto& [topic, info] : discovery.topics()) {
            if (recording.count(topic) || info.writers.empty() || info.types.empty()) continue;
            const bool reserved = topic.rfind("smx/", 0) == 0;
            if (!(wanted.count(topic) || (o.all && !reserved))) continue;
            const msg::MessageType* type = msg::findType(*info.types.begin());
            if (!type) {
                if (warned.insert(topic).second)
                    std::cerr << fmt::format("smx record: '{}' carries {}, not an smx type: not recorded\n", topic,
                                             *info.types.begin());
                continue;
            }
            uint16_t channel = 0;
            std::optional<uint16_t> view;
            {
                std::lock_guard<std::mutex> lock(rec->mutex);
                if (!rec->failure.empty()) break;
                try {
                    auto s = rec->schemas.find(type->name);
                    if (s == rec->schemas.end())
                        s = rec->schemas.emplace(type->name, rec->writer.addSchema(type->name, "omgidl", msg::kIdlText)).first;
                    channel = rec->writer.addChannel(s->second, topic, "cdr", {{"smx_type", type->name}});
                    if (o.foxglove) view = rec->views.add(topic, type->name);
                } catch (const mcap::McapError& e) {
                    rec->failure = e.what();
                    break;
                }
            }
            TopicRecording& tr = recording[topic];
            tr.serializer = std::make_unique<Serializer>(*type);
            const Serializer* ser = tr.serializer.get();
            Recorder* r = rec.get();
            const std::string name = topic;
            tr.reader = std::make_unique<AnyReader>(client, topic, *type, [r, ser, type, channel, view, name](const void* sample) {
                ser->serialize(sample, [&](const uint8_t* data, size_t length) {
                    const msg::Header& h = type->header(sample);
                    const uint64_t logTime = uint64_t(msg::nowNs());
                    // The view from the same CDR bytes, outside the lock (`smx convert --foxglove` does the same).
                    std::vector<uint8_t> viewCdr;
                    std::string viewError;
                    if (view) {
                        try {
                            viewCdr = foxglove::convert(type->name, data, length);
                        } catch (const foxglove::ConvertError& e) {
                            viewError = e.what();
                        }
                    }
                    std::lock_guard<std::mutex> lock(r->mutex);
                    if (!r->failure.empty()) return;
                    try {
                        r->writer.write(channel, uint32_t(h.seq()), logTime, uint64_t(h.stamp_ns()), data,
                                        length);
                        if (view && viewError.empty())
                            r->writer.write(*view, uint32_t(h.seq()), logTime, uint64_t(h.stamp_ns()), viewCdr.data(),
                                            viewCdr.size());
                    } catch (const mcap::McapError& e) {
                        r->failure = e.what();
                        return;
                    }
                    r->bytes += length;
                    ++r->counts[name];
                    if (!view) return;
                    if (!viewError.empty()) {
                        if (r->viewFailures[name]++ == 0)
                            std::cerr << fmt::format("smx record: {} message {}: no Foxglove view: {}\n", name, h.seq(),
                                                     viewError);
                        return;
                    }
                    r->viewBytes += viewCdr.size();
                    ++r->viewCounts[foxglove::viewTopic(name)];
                });
            }, "smx_reader_deep"); // 1000 samples of history: a recorder that falls behind catches up, loses nothing
            std::cout << fmt::format("smx record: recording {} ({}){}\n", topic, type->name,
                                     view ? fmt::format(", its Foxglove view on {} ({})", foxglove::viewTopic(topic),
                                                        foxglove::viewSchemaName(type->name))
                                          : "")
                      << std::flush;
        }
        {
            std::lock_guard<std::mutex> lock(rec->mutex);
            if (!rec->failure.empty()) break;
        }
        double left = 0.2;
        if (o.duration > 0) {
            const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (elapsed >= o.duration) break;
            left = std::min(left, o.duration - elapsed);
        }
        if (stopSignalWithin(left)) break;
    }
    recording.clear(); // readers gone: no more writes
    if (!rec->failure.empty()) {
        // Disk full or the file size limit: the file is ended where its last whole record is.
        std::cerr << "smx record: stopped: " << rec->failure << "\n";
        try {
            const uint64_t kept = rec->writer.salvage();
            std::cerr << fmt::format("smx record: {} ends after the last record that was written whole: {} messages "
                                     "readable (of {} received)\n",
                                     o.out, kept, [&] {
                                         uint64_t n = 0;
                                         for (const auto& [t, c] : rec->counts) n += c;
                                         return n;
                                     }());
        } catch (const mcap::McapError& e) {
            std::cerr << "smx record: " << e.what() << "\n";
        }
        return kFailure;
    }
    try {
        std::lock_guard<std::mutex> lock(rec->mutex);
        rec->writer.close();
    } catch (const mcap::McapError& e) {
        std::cerr << "smx record: " << e.what() << "\n";
        return kFailure;
    }
    uint64_t total = 0;
    for (const auto& [topic, n] : rec->counts) total += n;
    std::cout << fmt::format("smx record: {} messages on {} topic(s), {:.1f} MB, in {}\n", total, rec->counts.size(),
                             double(rec->bytes) / 1e6, o.out);
    for (const auto& [topic, n] : rec->counts) std::cout << fmt::format("  {:<32} {}\n", topic, n);
    if (!rec->viewCounts.empty() || !rec->viewFailures.empty()) {
        uint64_t views = 0;
        for (const auto& [topic, n] : rec->viewCounts) views += n;
        std::cout << fmt::format("smx record: plus {} Foxglove view messages, {:.1f} MB\n", views,
                                 double(rec->viewBytes) / 1e6);
        for (const auto& [topic, n] : rec->viewCounts) std::cout << fmt::format("  {:<32} {}\n", topic, n);
        for (const auto& [topic, n] : rec->viewFailures)
            std::cout << fmt::format("  {:<32} {} message(s) without a view (see above)\n", topic, n);
    }
    return kOk;
}

} // namespace

void addRecord(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("record", "Record topics of the domain into an MCAP file");
    static RecordOptions o;
    cmd->add_option("topics", o.topics, "topics to record");
    cmd->add_option("-o,--out", o.out, "MCAP file to write")->capture_default_str();
    cmd->add_flag("--all", o.all, "every topic with an smx type (not the reserved smx/ topics)");
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_option("--duration", o.duration, "seconds to record (0: until Ctrl-C)")->check(CLI::Range(0.0, 1e9));
    cmd->add_flag("!--no-foxglove", o.foxglove,
                  "no Foxglove view channels (<topic>/foxglove: foxglove::PointCloud, RawImage, PoseInFrame)");
    cmd->callback([&status] { status = record(o); });
}

} // namespace smx::cli
