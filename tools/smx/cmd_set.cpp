// smx component set <component> <property>=<value>...: a Control request on smx/control, answered
// by the host that runs the component on smx/control/reply. Any participant on the domain can ask.
#include "common.h"

#include <smx/dds.h>

#include <smx/msg/types.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <optional>
#include <random>

namespace smx::cli {
namespace {

class ReplyReader : public dds::fdds::DataReaderListener
{
  public:
    ReplyReader(std::string source, uint64_t seq) : source_(std::move(source)), seq_(seq) {}
    void on_data_available(dds::fdds::DataReader* r) override
    {
        msg::ControlReply reply;
        dds::fdds::SampleInfo info;
        while (r->take_next_sample(&reply, &info) == dds::ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data || reply.request_source() != source_ || reply.request_seq() != seq_) continue;
            std::lock_guard<std::mutex> lock(mutex_);
            if (!reply_) reply_ = reply;
            cv_.notify_all();
        }
    }
    std::optional<msg::ControlReply> waitFor(std::chrono::milliseconds timeout)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, timeout, [&] { return reply_.has_value(); });
        return reply_;
    }

  private:
    std::string source_;
    uint64_t seq_;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::optional<msg::ControlReply> reply_;
};

struct SetOptions
{
    std::string component;
    std::vector<std::string> assignments;
    std::optional<int> domain;
    double timeout = 5.0;
};

int set(const SetOptions& o)
{
    msg::Control c;
    c.target(o.component);
    c.command("set");
    for (const std::string& a : o.assignments) {
        const auto eq = a.find('=');
        if (eq == std::string::npos || eq == 0) {
            std::cerr << fmt::format("smx component set: '{}': expected <property>=<value>\n", a);
            return kBadInput;
        }
        msg::KeyValue kv;
        kv.key(a.substr(0, eq));
        kv.value(a.substr(eq + 1));
        c.args().push_back(kv);
    }
    const int domain = dds::resolveDomain(o.domain, std::nullopt);
    dds::Participant participant(domain);
    const std::string source = fmt::format("smx-cli-{}", ::getpid());
    const uint64_t seq = std::random_device{}() | 1u;
    ReplyReader replies(source, seq);
    auto* reader = participant.createReader(dds::kControlReplyTopic, msg::typeOf<msg::ControlReply>(),
                                            dds::kReaderProfile, &replies);
    auto* writer = participant.createWriter(dds::kControlTopic, msg::typeOf<msg::Control>(), dds::kWriterProfile);
    c.header().source(source);
    c.header().seq(seq);
    // Sent again every 0.3 s until answered: hosts matched later get it too, and carry it out once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(int(o.timeout * 1000));
    std::optional<msg::ControlReply> reply;
    while (!reply && std::chrono::steady_clock::now() < deadline) {
        c.header().stamp_ns(msg::nowNs());
        writer->write(&c);
        reply = replies.waitFor(std::chrono::milliseconds(300));
    }
    reader->set_listener(nullptr);
    participant.deleteReader(reader);
    participant.deleteWriter(writer);
    if (!reply) {
        std::cerr << fmt::format("smx component set: no host running '{}' answered within {:.1f} s on domain {} "
                                 "(`smx monitor --domain {}` lists what runs)\n",
                                 o.component, o.timeout, domain, domain);
        return kFailure;
    }
    if (!reply->ok()) {
        std::cerr << fmt::format("smx component set: {}: {}\n", o.component, reply->message());
        return kBadInput;
    }
    std::cout << fmt::format("{}: {}\n", o.component, reply->message());
    return kOk;
}

}  // namespace

void addSet(CLI::App* component, int& status)
{
    auto* cmd = component->add_subcommand(
        "set", "Change dynamic properties of a running component (validated like scenario values)");
    static SetOptions o;
    cmd->add_option("component", o.component, "component name")->required();
    cmd->add_option("assignments", o.assignments, "<property>=<value> ...")->required();
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_option("--timeout", o.timeout, "seconds to wait for the answer")->default_val(5.0)->check(CLI::Range(0.1, 600.0));
    cmd->callback([&status] { status = set(o); });
}

}  // namespace smx::cli
