// Control requests over DDS: see control_client.h.
#include "control_client.h"

#include "common.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <iostream>
#include <condition_variable>
#include <mutex>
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

}  // namespace

std::optional<msg::ControlReply> controlRequest(dds::Participant& participant, msg::Control c, double timeoutS)
{
    static uint64_t counter = 0;
    const std::string source = fmt::format("smx-cli-{}", ::getpid());
    const uint64_t seq = (uint64_t(std::random_device{}()) << 20) + ++counter;
    ReplyReader replies(source, seq);
    auto* reader = participant.createReader(dds::kControlReplyTopic, msg::typeOf<msg::ControlReply>(),
                                            dds::kReaderProfile, &replies);
    auto* writer = participant.createWriter(dds::kControlTopic, msg::typeOf<msg::Control>(), dds::kWriterProfile);
    c.header().source(source);
    c.header().seq(seq);
    // Sent again every 0.3 s until answered: hosts matched later get it too, and carry it out once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeoutS * 1000));
    std::optional<msg::ControlReply> reply;
    while (!reply && std::chrono::steady_clock::now() < deadline) {
        c.header().stamp_ns(msg::nowNs());
        writer->write(&c);
        reply = replies.waitFor(std::chrono::milliseconds(300));
    }
    reader->set_listener(nullptr);
    participant.deleteReader(reader);
    participant.deleteWriter(writer);
    return reply;
}

int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit)
{
    const int d = dds::resolveDomain(domain, std::nullopt);
    dds::Participant participant(d);
    const std::string target = request.target();
    const std::optional<msg::ControlReply> reply = controlRequest(participant, std::move(request), timeoutS);
    if (!reply) {
        std::cerr << fmt::format("smx {}: no host running '{}' answered within {:.1f} s on domain {} "
                                 "(`smx monitor --domain {}` lists what runs)\n",
                                 command, target, timeoutS, d, d);
        return kFailure;
    }
    if (!reply->ok()) {
        std::cerr << fmt::format("smx {}: {}: {}\n", command, target, reply->message());
        return refusedExit;
    }
    std::cout << fmt::format("{}: {}{}\n", target, okPrefix, reply->message());
    return kOk;
}

}  // namespace smx::cli
