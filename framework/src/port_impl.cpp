#include "port_impl.h"

#include <Common.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <limits>

namespace smx::detail {

using dds::ReturnCode_t;

void PortStats::record(const msg::Header& h, bool checkSequence)
{
    std::lock_guard<std::mutex> lock(mutex_);
    ++count_;
    ++windowCount_;
    if (h.stamp_ns() > 0) windowLatencyMs_ += (msg::nowNs() - h.stamp_ns()) * 1e-6;
    if (checkSequence) takeSequence(h);
}

void PortStats::takeSequence(const msg::Header& h)
{
    // Bounded: a stranger writing under ever new source names must not grow it.
    if (lastSeq_.size() >= kMaxSources && !lastSeq_.count(h.source())) lastSeq_.clear();
    auto [it, inserted] = lastSeq_.try_emplace(h.source(), h.seq());
    if (!inserted) {
        if (h.seq() > it->second + 1) drops_ += h.seq() - it->second - 1;
        it->second = h.seq();
    }
}

bool PortStats::recordInvalid(const msg::Header& h, const std::string& kind)
{
    std::lock_guard<std::mutex> lock(mutex_);
    ++invalid_;
    takeSequence(h);
    // Kinds are the validators' fixed rule names, but for indexed fields; bounded all the same.
    const std::string& key = invalidKinds_.size() < 64 || invalidKinds_.count(kind) ? kind : std::string("other");
    return ++invalidKinds_[key] == 1;
}

PortStats::Snapshot PortStats::snapshot(bool advance)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (advance) {
        auto now = std::chrono::steady_clock::now();
        double dt = std::chrono::duration<double>(now - windowStart_).count();
        lastRateHz_ = dt > 0 ? windowCount_ / dt : 0;
        lastLatencyMs_ = windowCount_ ? windowLatencyMs_ / windowCount_ : 0;
        windowStart_ = now;
        windowCount_ = 0;
        windowLatencyMs_ = 0;
    }
    return Snapshot{count_, drops_, lastRateHz_, lastLatencyMs_, invalid_, invalidKinds_};
}

InputPort::InputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
                     bool required, Hooks hooks, const std::string& qosProfile)
    : PortBase(std::move(name), std::move(topic), type, required), participant_(p), hooks_(std::move(hooks)),
      sizer_(type.makeTopicType())
{
    reader_ = participant_.createReader(topic_, type_, qosProfile, this);
    const auto& qos = reader_->get_qos();
    const int32_t maxSamples = qos.resource_limits().max_samples;
    if (qos.history().kind == dds::fdds::KEEP_LAST_HISTORY_QOS && qos.history().depth > 0)
        depth_ = static_cast<size_t>(qos.history().depth);
    else
        depth_ = maxSamples > 0 ? static_cast<size_t>(maxSamples) : std::numeric_limits<size_t>::max();
    dds::fdds::DataReaderQos plainQos;
    if ((plain_ = plainCodecFor(type_)) && zeroCopyAllowed(participant_) && plainReaderQos(qos, plainQos)) {
        dedupe_ = true;
        try {
            plainReader_ = participant_.createReader(zeroCopyTopic(topic_), plain_->plainType, plainQos, &plainListener_);
        } catch (const std::exception& e) {
            zeroCopyProblem_ = e.what();
            dedupe_ = false;
        }
    }
}

InputPort::~InputPort()
{
    close();
}

void InputPort::close()
{
    if (reader_) {
        // A take() under way ends before closing_ is set; later ones do not touch the reader. No DDS
        // call under takeMutex_ but the take itself (a listener may hold the reader's own lock).
        {
            std::lock_guard<std::mutex> lock(takeMutex_);
            closing_ = true;
        }
        reader_->set_listener(nullptr);
        participant_.deleteReader(reader_);
        reader_ = nullptr;
    }
    if (plainReader_) {
        plainReader_->set_listener(nullptr);
        participant_.deleteReader(plainReader_);
        plainReader_ = nullptr;
    }
    clearQueue();
}

void InputPort::clearQueue()
{
    std::lock_guard<std::mutex> lock(queueMutex_);
    for (const Waiting& w : queue_) type_.destroy(w.sample);
    queue_.clear();
    queueBytes_ = 0;
    for (void* s : spare_) type_.destroy(s);
    spare_.clear();
}

void* InputPort::sampleToFill()
{
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        if (!spare_.empty()) {
            void* s = spare_.back();
            spare_.pop_back();
            return s;
        }
    }
    return type_.create();
}

void InputPort::recycle(void* sample)
{
    // With queueMutex_ held. A spare keeps its vectors' storage: the next sample of the same size is
    // taken without allocating (and faulting in) megabytes again.
    if (spare_.size() < kSpares) spare_.push_back(sample);
    else type_.destroy(sample);
}

void InputPort::on_data_available(dds::fdds::DataReader* reader)
{
    take(reader);
    // Coalesced: one drain queued at a time, the drain delivers everything there is.
    if (!pending_.exchange(true)) hooks_.post([this] { drain(); });
}

void InputPort::PlainListener::on_data_available(dds::fdds::DataReader* reader)
{
    port->takePlain(reader);
    if (!port->pending_.exchange(true)) port->hooks_.post([p = port] { p->drain(); });
}

void InputPort::PlainListener::on_subscription_matched(dds::fdds::DataReader*,
                                                       const dds::fdds::SubscriptionMatchedStatus& info)
{
    port->zeroCopyMatched_ = info.current_count;
}

void InputPort::on_subscription_matched(dds::fdds::DataReader*, const dds::fdds::SubscriptionMatchedStatus& info)
{
    matched_ = info.current_count;
    hooks_.post(hooks_.onMatched);
}

void InputPort::take(dds::fdds::DataReader* reader)
{
    std::lock_guard<std::mutex> takeLock(takeMutex_);
    if (closing_) return;
    dds::fdds::SampleInfo info;
    for (;;) {
        void* sample = sampleToFill();
        const bool got = reader->take_next_sample(sample, &info) == ReturnCode_t::RETCODE_OK;
        if (!got || !info.valid_data) {
            {
                std::lock_guard<std::mutex> lock(queueMutex_);
                recycle(sample);
            }
            if (got) continue;  // a disposal or unregistration, no data: look further
            break;
        }
        enqueue(sample, false, info.publication_handle);
    }
}

void InputPort::takePlain(dds::fdds::DataReader* reader)
{
    std::lock_guard<std::mutex> takeLock(takeMutex_);
    if (closing_) return;
    for (;;) {
        void* sample = sampleToFill();
        dds::fdds::InstanceHandle_t writer;
        const PlainCodec::Took took = plain_->takeNext(reader, sample, &writer);
        if (took != PlainCodec::Took::sample) {
            std::lock_guard<std::mutex> lock(queueMutex_);
            recycle(sample);  // overwritten while copied: lost, a gap in the sequence numbers
            if (took == PlainCodec::Took::nothing) break;
            continue;
        }
        enqueue(sample, true, writer);
    }
}

void InputPort::enqueue(void* sample, bool plain, const dds::fdds::InstanceHandle_t& writer)
{
    const size_t bytes = sizer_->getSerializedSizeProvider(sample)();
    std::lock_guard<std::mutex> lock(queueMutex_);
    if (dedupe_) {
        // The same sample by both ways: the writer had a reader without companion besides this one.
        const msg::Header& h = type_.header(sample);
        const ParticipantKey from = participantOf(writer);
        for (const Seen& s : seen_) {
            if (s.seq == h.seq() && s.stamp == h.stamp_ns() && s.from == from && s.source == h.source()) {
                recycle(sample);
                return;
            }
        }
        seen_.push_back({from, h.source(), h.seq(), h.stamp_ns()});
        if (seen_.size() > kSeen) seen_.pop_front();
    }
    {
        queue_.push_back({sample, bytes, plain});
        queueBytes_ += bytes;
        // Bounded by count and by bytes; the newest stays even when it alone is over the bytes.
        while (queue_.size() > depth_ || (queueBytes_ > kQueueBytes && queue_.size() > 1)) {
            queueBytes_ -= queue_.front().bytes;
            recycle(queue_.front().sample);
            queue_.pop_front();
        }
    }
}

void InputPort::drain()
{
    pending_ = false;
    if (!hooks_.accepting()) return;
    Waiting w{};
    bool more = false;
    {
        std::lock_guard<std::mutex> lock(queueMutex_);
        if (queue_.empty()) return;
        w = queue_.front();
        queue_.pop_front();
        queueBytes_ -= w.bytes;
        more = !queue_.empty();
    }
    struct Recycle
    {
        InputPort* port;
        void* sample;
        ~Recycle()
        {
            std::lock_guard<std::mutex> lock(port->queueMutex_);
            port->recycle(sample);
        }
    } recycleAfter{this, w.sample};
    const msg::Problem problem = type_.validate(w.sample);
    if (!problem.ok()) {
        if (stats_.recordInvalid(type_.header(w.sample), problem.kind) && hooks_.firstInvalid)
            hooks_.firstInvalid(*this, type_.header(w.sample), problem);
    } else {
        stats_.record(type_.header(w.sample), true);
        if (w.plain) ++zeroCopyCount_;
        if (callback_) hooks_.deliver([this, &w] { callback_(w.sample); });
    }
    // One sample per task: a property change, swap or timer queued meanwhile comes before the next
    // one. Failed or disconnected in the callback: the rest waits.
    if (more && hooks_.accepting() && !pending_.exchange(true)) hooks_.post([this] { drain(); });
}

OutputPort::OutputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
                       std::string source, const std::string& qosProfile)
    : PortBase(std::move(name), std::move(topic), type, false), participant_(p), source_(std::move(source))
{
    writer_ = participant_.createWriter(topic_, type_, qosProfile, this);
    dds::fdds::DataWriterQos plainQos;
    if ((plain_ = plainCodecFor(type_)) && zeroCopyAllowed(participant_) && plainWriterQos(writer_->get_qos(), plainQos)) {
        try {
            plainWriter_ = participant_.createWriter(zeroCopyTopic(topic_), plain_->plainType, plainQos, &plainListener_);
        } catch (const std::exception& e) {
            zeroCopyProblem_ = e.what();
        }
    }
}

OutputPort::~OutputPort() { close(); }

void OutputPort::close()
{
    std::lock_guard<std::mutex> lock(writeMutex_);
    if (writer_) {
        writer_->set_listener(nullptr);
        participant_.deleteWriter(writer_);
        writer_ = nullptr;
    }
    if (plainWriter_) {
        plainWriter_->set_listener(nullptr);
        participant_.deleteWriter(plainWriter_);
        plainWriter_ = nullptr;
    }
}

bool OutputPort::publish(void* sample)
{
    msg::Header& h = type_.mutableHeader(sample);
    h.source(source_);
    h.seq(++seq_);
    if (h.stamp_ns() == 0) h.stamp_ns(msg::nowNs());
    std::lock_guard<std::mutex> lock(writeMutex_);
    if (!writer_) return false;
    // Plain to the readers of this machine that have a companion; serialized while any other reader
    // is matched (another machine, a tool such as smx topic echo), or when the sample does not fit.
    // Each zero-copy input has both readers in its participant: readers_ tells who lacks one.
    bool anyPlain = false, anyOther = false;
    if (plainWriter_) {
        const auto now = std::chrono::steady_clock::now();
        std::lock_guard<std::mutex> readersLock(readersMutex_);
        for (const auto& [participant, r] : readers_) {
            anyPlain = anyPlain || r.companion > 0;
            anyOther = anyOther || r.topic > r.companion ||
                       (r.topic > 0 && r.companion > 0 && now - r.companionSince < kFreshCompanion);
        }
    }
    const bool plain = anyPlain && plain_->fits(sample) && plain_->write(plainWriter_, sample);
    bool sent = plain;
    // DataWriter::write(void*) returns bool in Fast DDS 2.x.
    if (!plain || anyOther) sent = writer_->write(sample) || sent;
    if (!sent) return false;
    stats_.record(h, false);
    if (plain) ++zeroCopyCount_;
    return true;
}

void OutputPort::PlainListener::on_publication_matched(dds::fdds::DataWriter*,
                                                       const dds::fdds::PublicationMatchedStatus& info)
{
    port->zeroCopyMatched_ = info.current_count;
    port->track(info, true);
}

void OutputPort::track(const dds::fdds::PublicationMatchedStatus& info, bool plain)
{
    std::lock_guard<std::mutex> lock(readersMutex_);
    const ParticipantKey key = participantOf(info.last_subscription_handle);
    Readers& r = readers_[key];
    (plain ? r.companion : r.topic) += info.current_count_change;
    if (plain && info.current_count_change > 0) r.companionSince = std::chrono::steady_clock::now();
    if (r.topic <= 0 && r.companion <= 0) readers_.erase(key);
}

void OutputPort::on_publication_matched(dds::fdds::DataWriter*, const dds::fdds::PublicationMatchedStatus& info)
{
    matched_ = info.current_count;
    track(info, false);
}

}  // namespace smx::detail
