// Control requests over DDS: see control_client.h.
#include "control_client.h"

#include "common.h"

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <fmt/format.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <iostream>
#include <condition_variable>
#include <mutex>
#include <random>

namespace smx::cli {

// Replies are taken on a DDS thread and kept for the request that waits for them (by source and seq).
class ControlClient::Replies : public dds::fdds::DataReaderListener
{
  public:
    explicit Replies(std::string source) : source_(std::move(source)) {}
    void on_data_available(dds::fdds::DataReader* r) override
    {
        msg::ControlReply reply;
        dds::fdds::SampleInfo info;
        while (r->take_next_sample(&reply, &info) == dds::ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data || reply.request_source() != source_) continue;
            std::lock_guard<std::mutex> lock(mutex_);
            if (reply.request_seq() != waitingSeq_ || reply_) continue;
            reply_ = reply;
            cv_.notify_all();
        }
    }
    void expect(uint64_t seq)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        waitingSeq_ = seq;
        reply_.reset();
    }
    std::optional<msg::ControlReply> waitFor(std::chrono::milliseconds timeout)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, timeout, [&] { return reply_.has_value(); });
        return reply_;
    }

  private:
    std::string source_;
    std::mutex mutex_;
    std::condition_variable cv_;
    uint64_t waitingSeq_ = 0;
    std::optional<msg::ControlReply> reply_;
};

ControlClient::ControlClient(dds::Participant& participant)
    : participant_(participant), source_(fmt::format("smx-cli-{}", ::getpid())),
      replies_(std::make_unique<Replies>(source_))
{
    reader_ = participant_.createReader(dds::kControlReplyTopic, msg::typeOf<msg::ControlReply>(), dds::kReaderProfile,
                                        replies_.get());
    writer_ = participant_.createWriter(dds::kControlTopic, msg::typeOf<msg::Control>(), dds::kWriterProfile);
}

ControlClient::~ControlClient()
{
    reader_->set_listener(nullptr);
    participant_.deleteReader(reader_);
    participant_.deleteWriter(writer_);
}

std::optional<msg::ControlReply> ControlClient::request(msg::Control c, double timeoutS)
{
    std::lock_guard<std::mutex> one(requestMutex_);
    static std::atomic<uint64_t> counter{0};
    const uint64_t seq = (uint64_t(std::random_device{}()) << 20) + ++counter;
    replies_->expect(seq);
    c.header().source(source_);
    c.header().seq(seq);
    // Sent again every 0.3 s until answered: hosts matched later get it too, and carry it out once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeoutS * 1000));
    std::optional<msg::ControlReply> reply;
    while (!reply && std::chrono::steady_clock::now() < deadline) {
        c.header().stamp_ns(msg::nowNs());
        writer_->write(&c);
        reply = replies_->waitFor(std::chrono::milliseconds(300));
    }
    return reply;
}

std::optional<msg::ControlReply> controlRequest(dds::Participant& participant, msg::Control c, double timeoutS)
{
    ControlClient client(participant);
    return client.request(std::move(c), timeoutS);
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
