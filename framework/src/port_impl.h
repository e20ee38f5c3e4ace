// Host-side ports over Fast DDS (private to the framework).
#pragma once

#include "plain_path.h"

#include <smx/dds.h>
#include <smx/ports.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <deque>
#include <memory>
#include <functional>
#include <map>
#include <mutex>
#include <set>

namespace smx::detail {

// Counts, rate, latency from header stamps and drops from header sequence numbers.
class PortStats
{
  public:
    void record(const msg::Header& h, bool checkSequence);
    // A sample dropped by validation: counted by `kind`, its sequence number taken (so that it is no
    // gap). True for the first sample of that kind.
    bool recordInvalid(const msg::Header& h, const std::string& kind);
    struct Snapshot
    {
        uint64_t count = 0;
        uint64_t drops = 0;
        double rateHz = 0;
        double latencyMs = 0;
        uint64_t invalid = 0;
        std::map<std::string, uint64_t> invalidKinds;
    };
    // With `advance`, rate and latency over the time since the previous advancing snapshot, and a
    // new window starts; without, the figures of the last completed window.
    Snapshot snapshot(bool advance);

  private:
    void takeSequence(const msg::Header& h);  // with mutex_ held

    std::mutex mutex_;
    uint64_t count_ = 0;
    uint64_t invalid_ = 0;
    std::map<std::string, uint64_t> invalidKinds_;
    uint64_t drops_ = 0;
    uint64_t windowCount_ = 0;
    double windowLatencyMs_ = 0;
    std::chrono::steady_clock::time_point windowStart_ = std::chrono::steady_clock::now();
    double lastRateHz_ = 0;
    double lastLatencyMs_ = 0;
    std::map<std::string, uint64_t> lastSeq_;  // per source (at most kMaxSources, then it starts afresh)
    static constexpr size_t kMaxSources = 1024;
};

class PortBase : public PortImpl
{
  public:
    PortBase(std::string name, std::string topic, const msg::MessageType& type, bool required)
        : name_(std::move(name)), topic_(std::move(topic)), type_(type), required_(required) {}
    const std::string& name() const override { return name_; }
    const std::string& topic() const override { return topic_; }
    const msg::MessageType& type() const override { return type_; }
    int matched() const override { return matched_.load(); }
    // On the zero-copy path (plain_path.h): endpoints matched, and messages delivered or published.
    int zeroCopyMatched() const { return zeroCopyMatched_.load(); }
    uint64_t zeroCopyCount() const { return zeroCopyCount_.load(); }
    bool required() const { return required_; }
    PortStats& stats() { return stats_; }

  protected:
    std::string name_;
    std::string topic_;
    const msg::MessageType& type_;
    bool required_;
    std::atomic<int> matched_{0};
    std::atomic<int> zeroCopyMatched_{0};
    std::atomic<uint64_t> zeroCopyCount_{0};
    PortStats stats_;
    // For countCloudCopy: "<participant name>, <input|output> '<port>'" (clouds only).
    std::string copier_;
    void countCopy(const char* what, size_t points, const msg::Header& h) const
    {
        countCloudCopy(topic_, copier_ + ": " + what, points, h.stamp_ns());
    }
};

// An input: samples are taken from the DDS reader as they arrive (on Fast DDS's listener thread) into
// the port's own queue, and delivered from there on the component's executor. The queue is bounded
// twice: by the reader profile's history depth (samples) and by kQueueBytes (serialized bytes, the
// newest sample always kept); past either the oldest waiting sample is dropped (a gap in its source's
// sequence numbers, counted as a drop). So a consumer slower than a camera holds a few megabytes of
// its clouds, not 32 of them, while small messages keep the depth their profile gives.
// An input of PointCloud or LabeledPointCloud also reads the zero-copy companion topic (plain_path.h);
// a sample that came both ways (while a writer still serves a reader without companion) is delivered
// once.
class InputPort : public PortBase, public dds::fdds::DataReaderListener
{
  public:
    static constexpr size_t kQueueBytes = 24u << 20;  // 24 MiB: 5 VGA clouds (4.6 MB), 4 labeled (5.8 MB)

    // `post` queues work on the component's thread; `onMatched` runs there after a match change;
    // `deliver` runs the callback under the component's error guard.
    struct Hooks
    {
        std::function<void(std::function<void()>)> post;
        std::function<void()> onMatched;
        std::function<bool()> accepting;
        std::function<void(const std::function<void()>&)> deliver;
        // A sample dropped by validation, the first of its kind on this port.
        std::function<void(const InputPort&, const msg::Header&, const msg::Problem&)> firstInvalid;
        // The first sample on this port that its writer overwrote while an onView callback read it.
        std::function<void(const InputPort&, const msg::Header&)> firstOverwritten;
    };
    InputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
              bool required, Hooks hooks, const std::string& qosProfile = dds::kReaderProfile);
    ~InputPort() override;

    bool isInput() const override { return true; }
    bool publish(void*) override { throw std::logic_error("publish() on input port '" + name_ + "'"); }
    void setCallback(std::function<void(const void*)> cb) override;
    void setViewCallback(std::function<void(const CloudView&)> cb) override;
    CloudLoan loan(uint32_t, uint32_t) override { throw std::logic_error("loan() on input port '" + name_ + "'"); }
    bool publishLoan(CloudLoan&) override { throw std::logic_error("publish() on input port '" + name_ + "'"); }
    void discardLoan(CloudLoan& loan) noexcept override { loan.reset(); }
    // Both callbacks (at most one is set), to restore after a failed swap.
    struct Callbacks
    {
        std::function<void(const void*)> sample;
        std::function<void(const CloudView&)> view;
    };
    Callbacks callbacks() const { return {callback_, viewCallback_}; }
    void setCallbacks(const Callbacks& c);
    void close();
    // Why a port whose type has a plain form has no zero-copy companion (empty: it has one, or the
    // path is off by $SMX_ZERO_COPY, security or durability).
    const std::string& zeroCopyProblem() const { return zeroCopyProblem_; }
    // Delivers what the queue holds (on the component's thread). Samples that arrive before the
    // component is connected wait in the queue until then.
    void drain();
    // Nothing waits to be delivered: the queue is empty and the readers hold no sample not taken yet.
    bool idle();

    void on_data_available(dds::fdds::DataReader* reader) override;
    void on_subscription_matched(dds::fdds::DataReader* reader,
                                 const dds::fdds::SubscriptionMatchedStatus& info) override;

  private:
    struct Waiting
    {
        void* sample = nullptr;  // a sample of type_, or
        std::unique_ptr<PlainLoan> loan;  // a plain sample lent by the companion reader (for a view)
        size_t bytes = 0;  // serialized size (0 for a loan: the writer's shared memory)
        bool plain = false;  // came by the zero-copy path
    };
    void take(dds::fdds::DataReader* reader);  // from the reader into the queue (its listener's thread)
    void takePlain(dds::fdds::DataReader* reader);  // the same from the companion reader
    void takeLocked(dds::fdds::DataReader* reader);
    void takePlainLocked(dds::fdds::DataReader* reader);
    // Returns the loans dropped from the queue (returning_) to the companion reader; with none of the
    // port's locks held (lock order: the companion reader's, takeMutex_, queueMutex_).
    void returnLoans();
    // With takeMutex_ held; `writer`: the publication handle of the writer it came from.
    void enqueue(Waiting w, const msg::Header& h, const dds::fdds::InstanceHandle_t& writer);
    // With queueMutex_ held: drops the oldest waiting sample, or the oldest loan.
    void dropOldest(bool loan);
    // Runs the callback set on a valid sample.
    void deliverValid(Waiting& w, const msg::Header& h);
    void clearQueue();
    void* sampleToFill();        // a spare sample, else a new one
    void recycle(void* sample);  // with queueMutex_ held
    static constexpr size_t kSpares = 2;

    struct PlainListener : dds::fdds::DataReaderListener
    {
        InputPort* port;
        explicit PlainListener(InputPort* p) : port(p) {}
        void on_data_available(dds::fdds::DataReader* reader) override;
        void on_subscription_matched(dds::fdds::DataReader*, const dds::fdds::SubscriptionMatchedStatus& info) override;
    };
    // The newest sequence number queued per writing participant and source (only with a companion).
    // Participants that send plain samples are smx ports, whose sequence numbers only grow (a swap
    // keeps the ports; a restarted process is another participant): from them, a sample not newer is
    // a serialized copy of one that came plain, one overtaken by its plain successor, or a plain one
    // taken a second time (its slot refilled and written while the reader still held it), and is
    // dropped. Others (tools, replays of recordings) are taken as they come.
    struct Newest
    {
        ParticipantKey from;  // the writer's participant
        std::string source;
        uint64_t seq;
        bool plain;  // it sent plain samples
    };
    static constexpr size_t kNewest = 64;

    dds::Participant& participant_;
    Hooks hooks_;
    dds::fdds::DataReader* reader_ = nullptr;
    const PlainCodec* plain_ = nullptr;  // for PointCloud and LabeledPointCloud, with or without companion
    dds::fdds::DataReader* plainReader_ = nullptr;
    PlainListener plainListener_{this};
    std::string zeroCopyProblem_;
    std::atomic<bool> dedupe_{false};
    std::vector<Newest> newest_;  // under queueMutex_
    std::unique_ptr<dds::fdds::TopicDataType> sizer_;  // serialized sizes of samples
    std::mutex queueMutex_;
    std::mutex takeMutex_;
    bool closing_ = false;  // under takeMutex_
    std::deque<Waiting> queue_;
    std::vector<std::unique_ptr<PlainLoan>> returning_;  // dropped loans to return, under queueMutex_
    std::vector<void*> spare_;  // delivered samples kept for reuse (at most kSpares)
    size_t queueBytes_ = 0;
    size_t depth_ = 32;  // the profile's KEEP_LAST depth (KEEP_ALL: max_samples, unlimited when <= 0)
    size_t loans_ = 0;    // in queue_, at most kHeldLoans
    std::atomic<bool> pending_{false};
    std::function<void(const void*)> callback_;
    std::function<void(const CloudView&)> viewCallback_;
    std::atomic<bool> lend_{false};       // companion samples are queued as loans (a view callback is set)
};

class OutputPort : public PortBase, public dds::fdds::DataWriterListener
{
  public:
    OutputPort(dds::Participant& p, std::string name, std::string topic, const msg::MessageType& type,
               std::string source, const std::string& qosProfile = dds::kWriterProfile);
    ~OutputPort() override;

    bool isInput() const override { return false; }
    bool publish(void* sample) override;
    void setCallback(std::function<void(const void*)>) override
    {
        throw std::logic_error("onMessage() on output port '" + name_ + "'");
    }
    void setViewCallback(std::function<void(const CloudView&)>) override
    {
        throw std::logic_error("onView() on output port '" + name_ + "'");
    }
    CloudLoan loan(uint32_t width, uint32_t height) override;
    bool publishLoan(CloudLoan& loan) override;
    void discardLoan(CloudLoan& loan) noexcept override;
    void close();
    const std::string& zeroCopyProblem() const { return zeroCopyProblem_; }
    // Until every reliable reader matched has acknowledged what was written, or `timeout`; false then.
    bool waitAcknowledged(std::chrono::milliseconds timeout);

    void on_publication_matched(dds::fdds::DataWriter* writer,
                                const dds::fdds::PublicationMatchedStatus& info) override;

  private:
    struct PlainListener : dds::fdds::DataWriterListener
    {
        OutputPort* port;
        explicit PlainListener(OutputPort* p) : port(p) {}
        void on_publication_matched(dds::fdds::DataWriter*, const dds::fdds::PublicationMatchedStatus& info) override;
    };
    // A reader matched (change > 0) or gone on the topic (plain false) or on the companion.
    void track(const dds::fdds::PublicationMatchedStatus& info, bool plain);
    // Who needs what now (see readers_): plain to some participant, serialized to some.
    struct Route
    {
        bool plain = false;
        bool serialized = false;
    };
    Route route();
    // Sets source, seq and (when 0) stamp.
    void stamp(msg::Header& h);
    // Readers matched per participant: on the topic, on the companion. A participant with more of the
    // first needs the serialized sample (a tool, another machine, a companion not matched yet); one
    // with companions only (an input whose topic reader is not matched yet, or a dead process whose
    // endpoints linger until its lease ends) needs nothing more.
    // A companion just matched here may not have matched this writer on its side yet, and data sharing
    // does not repair for a volatile reader what came before (seen: a restarted verifier never got the
    // cloud sent for it): for its first kFreshCompanion the participant gets the serialized sample too.
    static constexpr std::chrono::milliseconds kFreshCompanion{2000};
    struct Readers
    {
        int topic = 0;
        int companion = 0;
        std::chrono::steady_clock::time_point companionSince;
    };
    std::mutex readersMutex_;
    std::map<ParticipantKey, Readers> readers_;

    dds::Participant& participant_;
    dds::fdds::DataWriter* writer_ = nullptr;
    const PlainCodec* plain_ = nullptr;
    dds::fdds::DataWriter* plainWriter_ = nullptr;
    std::string zeroCopyProblem_;
    PlainListener plainListener_{this};
    std::string source_;
    std::atomic<uint64_t> seq_{0};
    std::mutex writeMutex_;
    // Loans: plain samples lent and not yet published or discarded (under writeMutex_; close()
    // discards them), a message kept for loans without the plain path and for serialized copies.
    std::set<void*> lent_;
    std::mutex spareMutex_;
    void* spare_ = nullptr;
    void* takeSpare();
    void putSpare(void* msg);
};

}  // namespace smx::detail
