// Readers and writers of any smx message type (a msg::MessageType of the registry generated from
// idl/*.idl), and typed ones over them; the CDR serialization of a type. No Fast DDS type appears
// here (framework/src/any_topic.cpp wraps it).
#pragma once

#include <smx/domain.h>
#include <smx/msg/registry.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace smx {

class Client;
namespace dds {
class Participant;
}

// The QoS of one reader or writer given in code: a profile of the QoS file (empty: Fast DDS's own
// defaults) with changes. For benchmarks that compare smx's profiles with Fast DDS's defaults;
// components and tools name profiles only.
struct EndpointQos
{
    std::string profile;
    std::optional<bool> reliable;
    std::optional<int> keepLast;         // history: keep the last n; 0: keep all
    std::optional<bool> transientLocal;  // durability; false: volatile
    std::optional<bool> dataSharing;     // true: on (creating the endpoint fails rather than falling back)
    enum class Memory { Profile, Preallocated, PreallocatedWithRealloc, Dynamic };
    Memory memory = Memory::Profile;     // history memory policy
    std::optional<bool> asynchronous;    // writers: asynchronous publishing
    std::optional<double> heartbeatMs;   // writers: heartbeat period
    std::optional<double> nackResponseMs;       // writers: delay before answering a NACK
    std::string flowController;                 // writers (asynchronous): a flow controller of the Client
    std::optional<double> heartbeatResponseMs;  // readers: delay before answering a heartbeat
    bool loans = false;                  // readers: take loaned samples (no copy; plain types over data sharing)

    EndpointQos() = default;
    EndpointQos(std::string p) : profile(std::move(p)) {}  // NOLINT: a profile name converts
    EndpointQos(const char* p) : profile(p) {}            // NOLINT
    // Whether anything beyond the profile is asked for.
    bool changed() const;
};

// Called with the number of endpoints matched now, on a DDS thread, whenever it changes.
using MatchedFn = std::function<void(int current)>;

// A reader of `type` on `topic`, calling `onSample` on a DDS thread for every valid sample (one at a
// time; the sample is valid during the call only). Once destroyed no callback runs: one under way
// finishes first.
class AnyReader
{
  public:
    AnyReader(Client& client, const std::string& topic, const msg::MessageType& type,
              std::function<void(const void*)> onSample, const EndpointQos& qos = dds::kReaderProfile,
              MatchedFn onMatched = {});
    AnyReader(dds::Participant& participant, const std::string& topic, const msg::MessageType& type,
              std::function<void(const void*)> onSample, const EndpointQos& qos = dds::kReaderProfile,
              MatchedFn onMatched = {});
    ~AnyReader();
    AnyReader(const AnyReader&) = delete;
    AnyReader& operator=(const AnyReader&) = delete;

    // Writers matched now.
    int matched() const;
    const msg::MessageType& type() const;
    // How long taking the sample being delivered took (ms; valid during onSample).
    double lastTakeMs() const;
    // The reader's reliability and history, e.g. "reliable, keep last 4".
    std::string qosSummary() const;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

// A writer of `type` on `topic`.
class AnyWriter
{
  public:
    AnyWriter(Client& client, const std::string& topic, const msg::MessageType& type,
              const EndpointQos& qos = dds::kWriterProfile, MatchedFn onMatched = {});
    AnyWriter(dds::Participant& participant, const std::string& topic, const msg::MessageType& type,
              const EndpointQos& qos = dds::kWriterProfile, MatchedFn onMatched = {});
    ~AnyWriter();
    AnyWriter(const AnyWriter&) = delete;
    AnyWriter& operator=(const AnyWriter&) = delete;

    // `sample` is of type() (or from loan()); false when DDS refuses it.
    bool write(const void* sample);
    // A sample of the writer's own memory (data sharing of a plain type: readers get it without a
    // copy), to fill and write(); nullptr when DDS cannot lend one.
    void* loan();
    // The writer's reliability and history, e.g. "reliable, keep last 4".
    std::string qosSummary() const;
    // Readers matched now.
    int matched() const;
    // Waits until `n` readers are matched; false on timeout.
    bool waitMatched(int n, std::chrono::milliseconds timeout) const;
    // Waits until every matched reader has acknowledged what was written (reliable writers); false on timeout.
    bool waitAcknowledged(std::chrono::milliseconds timeout);
    const msg::MessageType& type() const;

    struct Impl;

  private:
    std::unique_ptr<Impl> impl_;
};

// A typed reader: `onSample(const T&)` for every sample.
template <class T>
class Reader
{
  public:
    template <class Host>
    Reader(Host& host, const std::string& topic, std::function<void(const T&)> onSample,
           const EndpointQos& profile = dds::kReaderProfile, MatchedFn onMatched = {})
        : reader_(host, topic, msg::typeOf<T>(),
                  [fn = std::move(onSample)](const void* s) { fn(*static_cast<const T*>(s)); }, profile,
                  std::move(onMatched))
    {
    }
    int matched() const { return reader_.matched(); }
    double lastTakeMs() const { return reader_.lastTakeMs(); }
    std::string qosSummary() const { return reader_.qosSummary(); }

  private:
    AnyReader reader_;
};

// A typed writer.
template <class T>
class Writer
{
  public:
    template <class Host>
    Writer(Host& host, const std::string& topic, const EndpointQos& profile = dds::kWriterProfile,
           MatchedFn onMatched = {})
        : writer_(host, topic, msg::typeOf<T>(), profile, std::move(onMatched))
    {
    }
    bool write(const T& sample) { return writer_.write(&sample); }
    // A loaned sample (AnyWriter::loan), written with write(*loaned).
    T* loan() { return static_cast<T*>(writer_.loan()); }
    std::string qosSummary() const { return writer_.qosSummary(); }
    int matched() const { return writer_.matched(); }
    bool waitMatched(int n, std::chrono::milliseconds timeout) const { return writer_.waitMatched(n, timeout); }
    bool waitAcknowledged(std::chrono::milliseconds timeout) { return writer_.waitAcknowledged(timeout); }

  private:
    AnyWriter writer_;
};

// The CDR serialization (with its encapsulation, as on the wire and in MCAP files) of one type.
class Serializer
{
  public:
    explicit Serializer(const msg::MessageType& type);
    ~Serializer();
    Serializer(const Serializer&) = delete;
    Serializer& operator=(const Serializer&) = delete;

    // The serialized size of `sample` (an upper bound, as DDS computes it).
    uint32_t size(const void* sample) const;
    // Empty when the sample cannot be serialized.
    std::vector<uint8_t> serialize(const void* sample) const;
    // Calls `with` on the serialized bytes without copying them; false when it cannot serialize.
    bool serialize(const void* sample, const std::function<void(const uint8_t*, size_t)>& with) const;
    // Into `sample` (of this type); false when `data` is not one.
    bool deserialize(const uint8_t* data, size_t size, void* sample) const;
    const msg::MessageType& type() const { return type_; }

  private:
    struct Impl;
    const msg::MessageType& type_;
    std::unique_ptr<Impl> impl_;
};

}  // namespace smx
