// The zero-copy path of ports (private to the framework): a PointCloud or LabeledPointCloud of at
// most 640 x 480 points also travels as a bounded plain type (idl/PlainCloud.idl) on a companion
// topic that only processes of the same machine use, through Fast DDS data sharing with loaned
// samples: the writer fills a sample in shared memory, the reader copies it out, nothing is
// serialized or sent through a transport. Ports use it by themselves ($SMX_ZERO_COPY=on); components
// see no difference.
#pragma once

#include <smx/dds.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <array>
#include <cstdint>
#include <string>

namespace smx::detail {

// How one message type travels as a plain type.
struct PlainCodec
{
    const msg::MessageType& plainType;  // name and type support of the plain type
    // Whether `msg` can travel plain: at most 640 x 480 points, consistent sizes, names < 64 bytes.
    bool (*fits)(const void* msg);
    // Loans a sample from `w`, fills it from `msg` and writes it. False when Fast DDS refused.
    bool (*write)(dds::fdds::DataWriter* w, const void* msg);
    enum class Took { nothing, sample, overwritten };
    // Takes the next plain sample of `r` into `msg` (a sample of the message type) and returns the
    // loan; `overwritten`: the writer reused the shared sample while it was copied (lost). `writer`:
    // the sample's publication handle.
    Took (*takeNext)(dds::fdds::DataReader* r, void* msg, dds::fdds::InstanceHandle_t* writer);
};

// The participant part (GUID prefix) of an endpoint's instance handle.
using ParticipantKey = std::array<uint8_t, 12>;
ParticipantKey participantOf(const dds::fdds::InstanceHandle_t& h);

// nullptr for types without a plain form (every type but PointCloud and LabeledPointCloud).
const PlainCodec* plainCodecFor(const msg::MessageType& type);

// Whether ports of `p` use the path: when $SMX_ZERO_COPY is on (dds::zeroCopyFromEnvironment), and
// not with DDS Security (data sharing bypasses it).
bool zeroCopyAllowed(const dds::Participant& p);

// The companion topic of `topic` on this machine: "smx/zc/<16 hex digits of hostname, boot id and
// network namespace>" followed by the topic, so that processes of other machines (whose data sharing
// cannot reach this one's shared memory) never match it and get the serialized samples instead.
std::string zeroCopyTopic(const std::string& topic);

// The companions' QoS, from the port's: its reliability, KEEP_LAST at most kPlainDepth deep (each
// sample in the writer's shared pool is 4.6 or 5.8 MB), volatile, data sharing ON, preallocated.
// Empty (false) when the port's durability is not VOLATILE: late joiners then get the serialized
// history as before.
inline constexpr int kPlainDepth = 3;
bool plainWriterQos(const dds::fdds::DataWriterQos& port, dds::fdds::DataWriterQos& out);
bool plainReaderQos(const dds::fdds::DataReaderQos& port, dds::fdds::DataReaderQos& out);

}  // namespace smx::detail
