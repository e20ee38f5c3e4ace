// The control protocol's client and server (smx/control.h).
#include <smx/control.h>

#include <smx/client.h>
#include <smx/dds.h>

#include <fmt/format.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <random>

namespace smx {

ControlClient::ControlClient(Client& client) : ControlClient(client.participant()) {}

ControlClient::ControlClient(dds::Participant& participant) : source_(fmt::format("smx-cli-{}", ::getpid()))
{
    writer_ = std::make_unique<Writer<msg::Control>>(participant, dds::kControlTopic, dds::kWriterProfile);
    reader_ = std::make_unique<Reader<msg::ControlReply>>(
        participant, dds::kControlReplyTopic, [this](const msg::ControlReply& r) { onReply(r); }, dds::kReaderProfile);
}

ControlClient::~ControlClient()
{
    reader_.reset();
    writer_.reset();
}

// On a DDS thread: kept for the request that waits for it (by source and seq).
void ControlClient::onReply(const msg::ControlReply& reply)
{
    if (reply.request_source() != source_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    if (reply.request_seq() != waitingSeq_ || reply_) return;
    reply_ = reply;
    cv_.notify_all();
}

std::optional<msg::ControlReply> ControlClient::request(msg::Control c, double timeoutS)
{
    std::lock_guard<std::mutex> one(requestMutex_);
    static std::atomic<uint64_t> counter{0};
    const uint64_t seq = (uint64_t(std::random_device{}()) << 20) + ++counter;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        waitingSeq_ = seq;
        reply_.reset();
    }
    c.header().source(source_);
    c.header().seq(seq);
    // Sent again every 0.3 s until answered: servers matched later get it too, and carry it out once.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(int(timeoutS * 1000));
    std::optional<msg::ControlReply> reply;
    while (!reply && std::chrono::steady_clock::now() < deadline) {
        c.header().stamp_ns(msg::nowNs());
        writer_->write(c);
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, std::chrono::milliseconds(300), [&] { return reply_.has_value(); });
        reply = reply_;
    }
    return reply;
}

std::optional<msg::ControlReply> controlRequest(Client& client, msg::Control c, double timeoutS)
{
    ControlClient control(client);
    return control.request(std::move(c), timeoutS);
}

ControlServer::ControlServer(Client& client, std::string source, Handler handle,
                             std::function<bool(const msg::Control&)> longRunning)
    : ControlServer(client.participant(), std::move(source), std::move(handle), std::move(longRunning))
{
}

ControlServer::ControlServer(dds::Participant& participant, std::string source, Handler handle,
                             std::function<bool(const msg::Control&)> longRunning)
    : source_(std::move(source)), handle_(std::move(handle)), longRunning_(std::move(longRunning))
{
    replies_ = std::make_unique<Writer<msg::ControlReply>>(participant, dds::kControlReplyTopic, dds::kWriterProfile);
    requests_ = std::make_unique<Reader<msg::Control>>(
        participant, dds::kControlTopic, [this](const msg::Control& c) { onRequest(c); }, dds::kReaderProfile);
}

ControlServer::~ControlServer()
{
    stop();
    requests_.reset();
    replies_.reset();
}

void ControlServer::stop()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopped_ = true;
    }
    if (longThread_.joinable()) longThread_.join();
}

void ControlServer::onRequest(const msg::Control& c)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    const Id id{c.header().source(), c.header().seq()};
    if (auto it = handled_.find(id); it != handled_.end()) {
        answer(id, c, it->second);
        return;
    }
    if (running_.count(id)) return;  // answered when it is done
    if (longRunning_ && longRunning_(c)) {
        if (longThread_.joinable()) longThread_.join();  // an earlier one, answered
        running_.insert(id);
        longThread_ = std::thread([this, c, id] {
            msg::ControlReply r;
            const bool mine = handle_(c, r);
            std::lock_guard<std::mutex> lock(mutex_);
            running_.erase(id);
            if (mine && !stopped_) answer(id, c, std::move(r));
        });
        return;
    }
    msg::ControlReply reply;
    if (!handle_(c, reply)) return;  // another server's
    answer(id, c, std::move(reply));
}

void ControlServer::answer(const Id& id, const msg::Control& c, msg::ControlReply reply)
{
    if (!handled_.count(id)) {
        if (handled_.size() > 1000) handled_.clear();
        handled_[id] = reply;
    }
    reply.target(c.target());
    reply.request_source(id.first);
    reply.request_seq(id.second);
    reply.header().source(source_);
    reply.header().seq(++replySeq_);
    reply.header().stamp_ns(msg::nowNs());
    replies_->write(reply);
}

}  // namespace smx
