#include "plain_path.h"

#include <PlainCloud.h>
#include <PlainCloudPubSubTypes.h>
#include <PointCloud.h>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <type_traits>

namespace smx::detail {

namespace {

using dds::ReturnCode_t;
namespace fdds = dds::fdds;

constexpr size_t kMaxPoints = 640u * 480u;

void putName(std::array<char, 64>& dst, const std::string& s)
{
    const size_t n = std::min(s.size(), dst.size() - 1);  // fits() keeps names shorter than 64
    std::memcpy(dst.data(), s.data(), n);
    dst[n] = '\0';
}

std::string getName(const std::array<char, 64>& a)
{
    return std::string(a.data(), strnlen(a.data(), a.size()));
}

template <class T>
void copyInto(std::vector<T>& dst, const T* src, size_t n)
{
    dst.resize(n);  // a recycled sample keeps its storage: no allocation for a cloud of the same size
    std::memcpy(dst.data(), src, n * sizeof(T));
}

template <class Msg, class Plain, class PubSub>
struct Codec
{
    static constexpr bool kLabels = std::is_same_v<Msg, msg::LabeledPointCloud>;

    static const msg::MessageType& plainType()
    {
        static const msg::MessageType t{PubSub().getName(),
                                        []() -> fdds::TopicDataType* { return new PubSub(); },
                                        nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
        return t;
    }

    static bool fits(const void* p)
    {
        const Msg& m = *static_cast<const Msg*>(p);
        const size_t n = size_t{m.width()} * m.height();
        if (n == 0 || n > kMaxPoints || m.xyz().size() != 3 * n || m.rgb().size() != 3 * n) return false;
        if constexpr (kLabels) {
            if (m.labels().size() != n) return false;
        }
        return m.header().source().size() < 64 && m.header().frame_id().size() < 64;
    }

    static bool write(fdds::DataWriter* w, const void* p)
    {
        const Msg& m = *static_cast<const Msg*>(p);
        void* loan = nullptr;
        // Not initialized: every field used is written below (5.8 MB not zeroed first).
        if (w->loan_sample(loan) != ReturnCode_t::RETCODE_OK || !loan) return false;
        Plain& s = *static_cast<Plain*>(loan);
        putName(s.header().source(), m.header().source());
        putName(s.header().frame_id(), m.header().frame_id());
        s.header().seq(m.header().seq());
        s.header().stamp_ns(m.header().stamp_ns());
        s.width(m.width());
        s.height(m.height());
        std::memcpy(s.xyz().data(), m.xyz().data(), m.xyz().size() * sizeof(float));
        std::memcpy(s.rgb().data(), m.rgb().data(), m.rgb().size());
        if constexpr (kLabels) std::memcpy(s.labels().data(), m.labels().data(), m.labels().size() * sizeof(uint32_t));
        if (w->write(loan)) return true;
        w->discard_loan(loan);
        return false;
    }

    static PlainCodec::Took takeNext(fdds::DataReader* r, void* p, fdds::InstanceHandle_t* writer)
    {
        Msg& m = *static_cast<Msg*>(p);
        for (;;) {
            fdds::LoanableSequence<Plain> data;
            fdds::SampleInfoSeq infos;
            if (r->take(data, infos, 1) != ReturnCode_t::RETCODE_OK) return PlainCodec::Took::nothing;
            if (infos.length() == 0 || !infos[0].valid_data) {
                r->return_loan(data, infos);
                continue;
            }
            const Plain& s = data[0];
            *writer = infos[0].publication_handle;
            m.header().source(getName(s.header().source()));
            m.header().frame_id(getName(s.header().frame_id()));
            m.header().seq(s.header().seq());
            m.header().stamp_ns(s.header().stamp_ns());
            m.width(s.width());
            m.height(s.height());
            // A sample claiming more points than the plain type holds gets no points: validation
            // then drops it as inconsistent (width * height != points), as it would a serialized one.
            const size_t n = size_t{s.width()} * s.height();
            const size_t used = n <= kMaxPoints ? n : 0;
            copyInto(m.xyz(), s.xyz().data(), 3 * used);
            copyInto(m.rgb(), s.rgb().data(), 3 * used);
            if constexpr (kLabels) copyInto(m.labels(), s.labels().data(), used);
            // Data sharing lets a KEEP_LAST writer reuse the shared sample while it is read.
            const bool valid = r->is_sample_valid(&s, &infos[0]);
            r->return_loan(data, infos);
            return valid ? PlainCodec::Took::sample : PlainCodec::Took::overwritten;
        }
    }

    static const PlainCodec& codec()
    {
        static const PlainCodec c{plainType(), &fits, &write, &takeNext};
        return c;
    }
};

using CloudCodec = Codec<msg::PointCloud, msg::PlainCloudVga, msg::PlainCloudVgaPubSubType>;
using LabeledCodec = Codec<msg::LabeledPointCloud, msg::PlainLabeledCloudVga, msg::PlainLabeledCloudVgaPubSubType>;

// FNV-1a, 64 bit: the same in every process (std::hash need not be).
uint64_t fnv1a(const std::string& s)
{
    uint64_t h = 14695981039346656037ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

std::string machineKey()
{
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    std::string boot;
    std::ifstream("/proc/sys/kernel/random/boot_id") >> boot;
    // The network namespace too: processes in two of them are kept apart like two machines (they
    // may share /dev/shm, but whoever separated their networks did not mean them to share data).
    char netns[128] = {};
    if (readlink("/proc/self/ns/net", netns, sizeof netns - 1) < 0) netns[0] = '\0';
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx",
                  static_cast<unsigned long long>(fnv1a(std::string(host) + "/" + boot + "/" + netns)));
    return hex;
}

template <class Qos>
bool plainQos(const Qos& port, Qos& out)
{
    if (port.durability().kind != fdds::VOLATILE_DURABILITY_QOS) return false;
    out = port;
    int depth = port.history().kind == fdds::KEEP_LAST_HISTORY_QOS && port.history().depth > 0 ? port.history().depth
                                                                                               : kPlainDepth;
    depth = std::min(depth, kPlainDepth);
    out.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    out.history().depth = depth;
    out.resource_limits().max_instances = 1;
    out.resource_limits().max_samples_per_instance = depth;
    out.resource_limits().max_samples = depth;
    out.resource_limits().allocated_samples = depth;
    // ON, not AUTOMATIC: the companion exists for data sharing; when it cannot be set up, creating
    // it fails and the port stays serialized.
    out.data_sharing().on("");
    out.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
    return true;
}

}  // namespace

ParticipantKey participantOf(const fdds::InstanceHandle_t& h)
{
    ParticipantKey k{};
    std::memcpy(k.data(), h.value, k.size());
    return k;
}

const PlainCodec* plainCodecFor(const msg::MessageType& type)
{
    if (type.name == "smx::msg::PointCloud") return &CloudCodec::codec();
    if (type.name == "smx::msg::LabeledPointCloud") return &LabeledCodec::codec();
    return nullptr;
}

bool zeroCopyAllowed(const dds::Participant& p)
{
    return !p.secure() && dds::zeroCopyFromEnvironment();
}

std::string zeroCopyTopic(const std::string& topic)
{
    static const std::string prefix = dds::kZeroCopyTopicPrefix + machineKey();
    return prefix + (topic.rfind('/', 0) == 0 ? "" : "/") + topic;
}

bool plainWriterQos(const fdds::DataWriterQos& port, fdds::DataWriterQos& out) { return plainQos(port, out); }
bool plainReaderQos(const fdds::DataReaderQos& port, fdds::DataReaderQos& out) { return plainQos(port, out); }

}  // namespace smx::detail
