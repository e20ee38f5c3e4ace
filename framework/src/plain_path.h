// The zero-copy path of ports (private to the framework): a PointCloud or LabeledPointCloud of at
// most 640 x 480 points also travels as a bounded plain type (idl/PlainCloud.idl) on a companion
// topic that only processes of the same machine use, through Fast DDS data sharing with loaned
// samples: the writer fills a sample in shared memory, the reader copies it out (or, for an
// Input::onView callback, lends it), nothing is serialized or sent through a transport. Ports use it
// by themselves (unless $SMX_ZERO_COPY=off); components see no difference.
#pragma once

#include <smx/dds.h>
#include <smx/ports.h>

#include <Common.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <string>

namespace smx::detail {

// A plain sample taken with its loan: the sample stays in the writer's shared memory until this is
// destroyed, which returns the loan (so before its reader is deleted).
class PlainLoan
{
  public:
    virtual ~PlainLoan() = default;
    // False once the writer has begun to reuse the shared sample (a KEEP_LAST writer does not wait for
    // readers), or if it was filling it when taken: what was read of it since take() is then torn.
    virtual bool valid() const = 0;
    // A view of the sample; its header is `header`.
    virtual CloudView view() const = 0;
    // The rules of msg::validate for the message type.
    virtual msg::Problem validate() const = 0;
    // Into `msg`, a sample of the message type.
    virtual void copyTo(void* msg) const = 0;

    msg::Header header;                   // the sample's, as a message's
    dds::fdds::InstanceHandle_t writer;  // the sample's publication handle
};

// How one message type travels as a plain type.
struct PlainCodec
{
    const msg::MessageType& plainType;  // name and type support of the plain type
    // Whether `msg` can travel plain: at most 640 x 480 points, consistent sizes, names < 64 bytes.
    bool (*fits)(const void* msg);
    // Loans a sample from `w`, fills it from `msg` and writes it. False when Fast DDS refused.
    bool (*write)(dds::fdds::DataWriter* w, const void* msg);
    // The next plain sample of `r`, with its loan; nullptr when there is none.
    std::unique_ptr<PlainLoan> (*take)(dds::fdds::DataReader* r);
    // A view of `msg`, a sample of the message type (for onView callbacks of serialized samples).
    CloudView (*viewOf)(const void* msg);

    // Output::loan. A plain sample loaned from `w` for width x height points (at most VGA), its
    // fields (handle: the loaned sample); false when Fast DDS refused.
    bool (*loan)(dds::fdds::DataWriter* w, uint32_t width, uint32_t height, CloudLoan::Fields& f);
    // `msg`, a sample of the message type, sized for width x height points, and its fields.
    void (*prepare)(void* msg, uint32_t width, uint32_t height, CloudLoan::Fields& f);
    // Gives `h` to the loaned sample `plain` and writes it; false (the loan discarded) on failure.
    bool (*writeLoan)(dds::fdds::DataWriter* w, void* plain, const msg::Header& h);
    // The loaned sample `plain` with header `h` into `msg`, a sample of the message type.
    void (*toMessage)(const void* plain, const msg::Header& h, void* msg);
};

// The most points a plain sample holds (640 x 480).
inline constexpr size_t kPlainMaxPoints = 640u * 480u;

// The participant part (GUID prefix) of an endpoint's instance handle.
using ParticipantKey = std::array<uint8_t, 12>;
ParticipantKey participantOf(const dds::fdds::InstanceHandle_t& h);

// nullptr for types without a plain form (every type but PointCloud and LabeledPointCloud).
const PlainCodec* plainCodecFor(const msg::MessageType& type);

// Whether ports of `p` use the path: when $SMX_ZERO_COPY is on (dds::zeroCopyFromEnvironment, the
// default), not with DDS Security (data sharing bypasses it), and not when /dev/shm has less than
// kMinSharedMemory free: a writer's pool is 14 or 18 MB, mapped sparse, and filling it on a full
// tmpfs would end the process with SIGBUS. In that last case `problem` says why, for the port to
// log; the ports stay serialized.
bool zeroCopyAllowed(const dds::Participant& p, std::string& problem);
inline constexpr uint64_t kMinSharedMemory = 256ull << 20;
// Why `dir` cannot hold `need` more bytes (it cannot be read, or has less free), empty when it can.
std::string sharedMemoryProblem(const std::string& dir, uint64_t need);

// The companion topic of `topic` on this machine: "smx/zc/<16 hex digits of hostname, boot id and
// network namespace>" followed by the topic, so that processes of other machines (whose data sharing
// cannot reach this one's shared memory) never match it and get the serialized samples instead.
std::string zeroCopyTopic(const std::string& topic);

// The companions' QoS, from the port's: BEST_EFFORT (plain_path.cpp says why), KEEP_LAST at most kPlainDepth deep (each
// sample in the writer's shared pool is 4.6 or 5.8 MB), volatile, data sharing ON, preallocated.
// Empty (false) when the port's durability is not VOLATILE: late joiners then get the serialized
// history as before.
// A reader holds at most kHeldLoans samples lent to onView callbacks and waiting for them: the
// writer reuses its samples after kPlainDepth newer ones.
inline constexpr int kPlainDepth = 3;
inline constexpr int kHeldLoans = kPlainDepth - 1;
bool plainWriterQos(const dds::fdds::DataWriterQos& port, dds::fdds::DataWriterQos& out);
bool plainReaderQos(const dds::fdds::DataReaderQos& port, dds::fdds::DataReaderQos& out);

}  // namespace smx::detail
