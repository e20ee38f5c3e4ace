// AnyReader, AnyWriter and Serializer over Fast DDS (smx/any_topic.h).
#include <smx/any_topic.h>

#include <smx/client.h>
#include <smx/dds.h>

#include <fastdds/dds/core/LoanableCollection.hpp>
#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <atomic>
#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>

namespace smx {

bool EndpointQos::changed() const
{
    return reliable || keepLast || transientLocal || dataSharing || memory != Memory::Profile || asynchronous ||
           heartbeatMs || nackResponseMs || !flowController.empty() || heartbeatResponseMs;
}

namespace {

namespace rtps = eprosima::fastrtps::rtps;

// What readers and writers share of EndpointQos.
template <class Qos>
void applyCommon(const EndpointQos& e, Qos& q)
{
    if (e.reliable)
        q.reliability().kind = *e.reliable ? dds::fdds::RELIABLE_RELIABILITY_QOS : dds::fdds::BEST_EFFORT_RELIABILITY_QOS;
    if (e.keepLast) {
        q.history().kind = *e.keepLast > 0 ? dds::fdds::KEEP_LAST_HISTORY_QOS : dds::fdds::KEEP_ALL_HISTORY_QOS;
        if (*e.keepLast > 0) q.history().depth = *e.keepLast;
    }
    if (e.transientLocal)
        q.durability().kind =
            *e.transientLocal ? dds::fdds::TRANSIENT_LOCAL_DURABILITY_QOS : dds::fdds::VOLATILE_DURABILITY_QOS;
    if (e.dataSharing) {
        if (*e.dataSharing)
            q.data_sharing().on("");
        else
            q.data_sharing().off();
    }
    switch (e.memory) {
    case EndpointQos::Memory::Profile: break;
    case EndpointQos::Memory::Preallocated: q.endpoint().history_memory_policy = rtps::PREALLOCATED_MEMORY_MODE; break;
    case EndpointQos::Memory::PreallocatedWithRealloc:
        q.endpoint().history_memory_policy = rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
        break;
    case EndpointQos::Memory::Dynamic: q.endpoint().history_memory_policy = rtps::DYNAMIC_RESERVE_MEMORY_MODE; break;
    }
}

eprosima::fastrtps::Duration_t durationMs(double ms)
{
    const int64_t ns = static_cast<int64_t>(ms * 1e6);
    return eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000));
}

template <class Qos>
std::string summary(const Qos& q)
{
    const bool reliable = q.reliability().kind == dds::fdds::RELIABLE_RELIABILITY_QOS;
    const std::string history = q.history().kind == dds::fdds::KEEP_ALL_HISTORY_QOS
                                    ? std::string("keep all")
                                    : fmt::format("keep last {}", q.history().depth);
    return fmt::format("{}, {}", reliable ? "reliable" : "best effort", history);
}

// The samples of one take with loans (their buffers are the reader's, returned after use).
class LoanedSamples : public dds::fdds::LoanableCollection
{
  protected:
    void resize(size_type) override {}  // never called: an empty collection is only ever lent to
};

}  // namespace

struct AnyReader::Impl : dds::fdds::DataReaderListener
{
    Impl(dds::Participant& p, const msg::MessageType& t, std::function<void(const void*)> fn, MatchedFn m)
        : participant(p), type(t), sample(t.create()), onSample(std::move(fn)), onMatched(std::move(m))
    {
    }
    ~Impl() override { type.destroy(sample); }
    void on_data_available(dds::fdds::DataReader* r) override
    {
        using Clock = std::chrono::steady_clock;
        std::lock_guard<std::mutex> lock(mutex);
        if (detached) return;
        if (loans) {
            LoanedSamples data;
            dds::fdds::SampleInfoSeq infos;
            while (r->take(data, infos) == dds::ReturnCode_t::RETCODE_OK) {
                for (dds::fdds::LoanableCollection::size_type i = 0; i < infos.length(); ++i) {
                    if (infos[i].valid_data) onSample(data.buffer()[i]);
                }
                r->return_loan(data, infos);
            }
            return;
        }
        dds::fdds::SampleInfo info;
        for (;;) {
            const auto t0 = Clock::now();
            if (r->take_next_sample(sample, &info) != dds::ReturnCode_t::RETCODE_OK) break;
            takeMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
            if (info.valid_data) onSample(sample);
        }
    }
    void on_subscription_matched(dds::fdds::DataReader*, const dds::fdds::SubscriptionMatchedStatus& s) override
    {
        matched = s.current_count;
        if (onMatched) onMatched(s.current_count);
    }

    dds::Participant& participant;
    const msg::MessageType& type;
    void* sample;
    std::function<void(const void*)> onSample;
    MatchedFn onMatched;
    std::mutex mutex;  // a callback under way finishes before the reader goes
    bool detached = false;
    std::atomic<int> matched{0};
    bool loans = false;
    double takeMs = 0;
    dds::fdds::DataReader* reader = nullptr;
};

AnyReader::AnyReader(Client& client, const std::string& topic, const msg::MessageType& type,
                     std::function<void(const void*)> onSample, const EndpointQos& qos, MatchedFn onMatched)
    : AnyReader(client.participant(), topic, type, std::move(onSample), qos, std::move(onMatched))
{
}

AnyReader::AnyReader(dds::Participant& participant, const std::string& topic, const msg::MessageType& type,
                     std::function<void(const void*)> onSample, const EndpointQos& qos, MatchedFn onMatched)
    : impl_(std::make_unique<Impl>(participant, type, std::move(onSample), std::move(onMatched)))
{
    impl_->loans = qos.loans;
    if (!qos.changed()) {
        impl_->reader = participant.createReader(topic, type, qos.profile, impl_.get());
        return;
    }
    dds::fdds::DataReaderQos q = participant.readerQos(qos.profile);
    applyCommon(qos, q);
    if (qos.heartbeatResponseMs) q.reliable_reader_qos().times.heartbeatResponseDelay = durationMs(*qos.heartbeatResponseMs);
    impl_->reader = participant.createReader(topic, type, q, impl_.get());
}

AnyReader::~AnyReader()
{
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->detached = true;
    }
    impl_->participant.deleteReader(impl_->reader);
}

int AnyReader::matched() const { return impl_->matched; }

const msg::MessageType& AnyReader::type() const { return impl_->type; }

double AnyReader::lastTakeMs() const { return impl_->takeMs; }

std::string AnyReader::qosSummary() const { return summary(impl_->reader->get_qos()); }

struct AnyWriter::Impl : dds::fdds::DataWriterListener
{
    Impl(dds::Participant& p, const msg::MessageType& t, MatchedFn m)
        : participant(p), type(t), onMatched(std::move(m))
    {
    }
    void on_publication_matched(dds::fdds::DataWriter*, const dds::fdds::PublicationMatchedStatus& s) override
    {
        {
            std::lock_guard<std::mutex> lock(mutex);
            matched = s.current_count;
        }
        cv.notify_all();
        if (onMatched) onMatched(s.current_count);
    }

    dds::Participant& participant;
    const msg::MessageType& type;
    MatchedFn onMatched;
    mutable std::mutex mutex;
    mutable std::condition_variable cv;
    int matched = 0;
    std::string flowController;
    dds::fdds::DataWriter* writer = nullptr;
};

AnyWriter::AnyWriter(Client& client, const std::string& topic, const msg::MessageType& type,
                     const EndpointQos& qos, MatchedFn onMatched)
    : AnyWriter(client.participant(), topic, type, qos, std::move(onMatched))
{
}

AnyWriter::AnyWriter(dds::Participant& participant, const std::string& topic, const msg::MessageType& type,
                     const EndpointQos& qos, MatchedFn onMatched)
    : impl_(std::make_unique<Impl>(participant, type, std::move(onMatched)))
{
    if (!qos.changed()) {
        impl_->writer = participant.createWriter(topic, type, qos.profile, impl_.get());
        return;
    }
    dds::fdds::DataWriterQos q = participant.writerQos(qos.profile);
    applyCommon(qos, q);
    if (qos.asynchronous)
        q.publish_mode().kind = *qos.asynchronous ? dds::fdds::ASYNCHRONOUS_PUBLISH_MODE : dds::fdds::SYNCHRONOUS_PUBLISH_MODE;
    if (qos.heartbeatMs) q.reliable_writer_qos().times.heartbeatPeriod = durationMs(*qos.heartbeatMs);
    if (qos.nackResponseMs) q.reliable_writer_qos().times.nackResponseDelay = durationMs(*qos.nackResponseMs);
    if (!qos.flowController.empty()) {
        impl_->flowController = qos.flowController;  // the QoS keeps a pointer to it
        q.publish_mode().flow_controller_name = impl_->flowController.c_str();
    }
    impl_->writer = participant.createWriter(topic, type, q, impl_.get());
}

AnyWriter::~AnyWriter()
{
    impl_->participant.deleteWriter(impl_->writer);
}

bool AnyWriter::write(const void* sample)
{
    return impl_->writer->write(const_cast<void*>(sample));  // DataWriter::write(void*) returns bool
}

void* AnyWriter::loan()
{
    void* p = nullptr;
    return impl_->writer->loan_sample(p) == dds::ReturnCode_t::RETCODE_OK ? p : nullptr;
}

std::string AnyWriter::qosSummary() const { return summary(impl_->writer->get_qos()); }

int AnyWriter::matched() const
{
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->matched;
}

bool AnyWriter::waitMatched(int n, std::chrono::milliseconds timeout) const
{
    std::unique_lock<std::mutex> lock(impl_->mutex);
    return impl_->cv.wait_for(lock, timeout, [&] { return impl_->matched >= n; });
}

bool AnyWriter::waitAcknowledged(std::chrono::milliseconds timeout)
{
    const int64_t ms = timeout.count();
    return impl_->writer->wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(int32_t(ms / 1000), uint32_t((ms % 1000) * 1000000))) ==
           dds::ReturnCode_t::RETCODE_OK;
}

const msg::MessageType& AnyWriter::type() const { return impl_->type; }

struct Serializer::Impl
{
    std::unique_ptr<dds::fdds::TopicDataType> t;
};

Serializer::Serializer(const msg::MessageType& type)
    : type_(type), impl_(std::make_unique<Impl>(Impl{std::unique_ptr<dds::fdds::TopicDataType>(type.makeTopicType())}))
{
}

Serializer::~Serializer() = default;

uint32_t Serializer::size(const void* sample) const
{
    return impl_->t->getSerializedSizeProvider(const_cast<void*>(sample))();
}

std::vector<uint8_t> Serializer::serialize(const void* sample) const
{
    void* data = const_cast<void*>(sample);  // TopicDataType's interface; serialize only reads it
    eprosima::fastrtps::rtps::SerializedPayload_t payload(impl_->t->getSerializedSizeProvider(data)());
    if (!impl_->t->serialize(data, &payload)) return {};
    return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

bool Serializer::serialize(const void* sample, const std::function<void(const uint8_t*, size_t)>& with) const
{
    void* data = const_cast<void*>(sample);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(impl_->t->getSerializedSizeProvider(data)());
    if (!impl_->t->serialize(data, &payload)) return false;
    with(payload.data, payload.length);
    return true;
}

bool Serializer::deserialize(const uint8_t* data, size_t size, void* sample) const
{
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
    if (size) std::memcpy(payload.data, data, size);
    payload.length = uint32_t(size);
    return impl_->t->deserialize(&payload, sample);
}

}  // namespace smx
