#include "plain_path.h"
#include "seqlock.h"

#include <PlainCloud.h>
#include <PlainCloudPubSubTypes.h>
#include <smx/msg/type_support.h>
#include <PointCloud.h>
#include <smx/msg/validate.h>

#include <fastdds/dds/core/LoanableSequence.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <sys/statvfs.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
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

constexpr size_t kMaxPoints = kPlainMaxPoints;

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
                                        []() -> fdds::TopicDataType* { return msg::withNameOnly(new PubSub()); },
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

    static void putHeader(Plain& s, const msg::Header& h)
    {
        putName(s.header().source(), h.source());
        putName(s.header().frame_id(), h.frame_id());
        s.header().seq(h.seq());
        s.header().stamp_ns(h.stamp_ns());
    }

    static bool writeLoan(fdds::DataWriter* w, void* loan, const msg::Header& h)
    {
        Plain& s = *static_cast<Plain*>(loan);
        putHeader(s, h);
        endFill(s.header().generation());
        if (w->write(loan)) return true;
        w->discard_loan(loan);
        return false;
    }

    static bool write(fdds::DataWriter* w, const void* p)
    {
        const Msg& m = *static_cast<const Msg*>(p);
        void* loan = nullptr;
        // Not initialized: every field used is written below (5.8 MB not zeroed first).
        if (w->loan_sample(loan) != ReturnCode_t::RETCODE_OK || !loan) return false;
        Plain& s = *static_cast<Plain*>(loan);
        beginFill(s.header().generation());
        s.width(m.width());
        s.height(m.height());
        std::memcpy(s.xyz().data(), m.xyz().data(), m.xyz().size() * sizeof(float));
        std::memcpy(s.rgb().data(), m.rgb().data(), m.rgb().size());
        if constexpr (kLabels) std::memcpy(s.labels().data(), m.labels().data(), m.labels().size() * sizeof(uint32_t));
        return writeLoan(w, loan, m.header());
    }

    static bool loanSample(fdds::DataWriter* w, uint32_t width, uint32_t height, CloudLoan::Fields& f)
    {
        void* loan = nullptr;
        if (w->loan_sample(loan) != ReturnCode_t::RETCODE_OK || !loan) return false;
        Plain& s = *static_cast<Plain*>(loan);
        beginFill(s.header().generation());
        s.width(width);
        s.height(height);
        f.handle = loan;
        f.xyz = s.xyz().data();
        f.rgb = s.rgb().data();
        if constexpr (kLabels) f.labels = s.labels().data();
        f.zeroCopy = true;
        return true;
    }

    static void prepare(void* p, uint32_t width, uint32_t height, CloudLoan::Fields& f)
    {
        Msg& m = *static_cast<Msg*>(p);
        const size_t n = size_t{width} * height;
        m.width(width);
        m.height(height);
        m.xyz().resize(3 * n);
        m.rgb().resize(3 * n);
        f.handle = p;
        f.xyz = m.xyz().data();
        f.rgb = m.rgb().data();
        if constexpr (kLabels) {
            m.labels().resize(n);
            f.labels = m.labels().data();
        }
        f.zeroCopy = false;
    }

    static void toMessage(const void* plain, const msg::Header& h, void* p)
    {
        const Plain& s = *static_cast<const Plain*>(plain);
        Msg& m = *static_cast<Msg*>(p);
        const size_t n = size_t{s.width()} * s.height();  // at most VGA: loan() checked
        m.header() = h;
        m.width(s.width());
        m.height(s.height());
        copyInto(m.xyz(), s.xyz().data(), 3 * n);
        copyInto(m.rgb(), s.rgb().data(), 3 * n);
        if constexpr (kLabels) copyInto(m.labels(), s.labels().data(), n);
    }

    class Loan : public PlainLoan
    {
      public:
        explicit Loan(fdds::DataReader* r) : reader_(r) {}
        ~Loan() override
        {
            if (taken_) reader_->return_loan(data_, infos_);
        }
        // Takes the next sample with data; false when there is none.
        bool take()
        {
            for (;;) {
                if (reader_->take(data_, infos_, 1) != ReturnCode_t::RETCODE_OK) return false;
                taken_ = true;
                if (infos_.length() > 0 && infos_[0].valid_data) break;
                reader_->return_loan(data_, infos_);
                taken_ = false;
            }
            const Plain& s = data_[0];
            writer = infos_[0].publication_handle;
            generation_ = readBegin(s.header().generation());
            width_ = s.width();
            height_ = s.height();
            header.source(getName(s.header().source()));
            header.frame_id(getName(s.header().frame_id()));
            header.seq(s.header().seq());
            header.stamp_ns(s.header().stamp_ns());
            return true;
        }
        bool valid() const override
        {
            return readEnd(data_[0].header().generation(), generation_) &&
                   reader_->is_sample_valid(&data_[0], &infos_[0]);
        }
        CloudView view() const override
        {
            const Plain& s = data_[0];
            CloudView v;
            v.header = &header;
            v.width = width_;
            v.height = height_;
            v.xyz = s.xyz().data();
            v.rgb = s.rgb().data();
            if constexpr (kLabels) v.labels = s.labels().data();
            v.zeroCopy = true;
            return v;
        }
        msg::Problem validate() const override
        {
            const Plain& s = data_[0];
            const size_t n = points();
            const size_t labels = n;
            return msg::validateCloud(header, width_, height_, s.xyz().data(), 3 * n, 3 * n,
                                      kLabels ? &labels : nullptr);
        }
        void copyTo(void* p) const override
        {
            const Plain& s = data_[0];
            Msg& m = *static_cast<Msg*>(p);
            m.header() = header;
            m.width(width_);
            m.height(height_);
            const size_t used = points();
            copyInto(m.xyz(), s.xyz().data(), 3 * used);
            copyInto(m.rgb(), s.rgb().data(), 3 * used);
            if constexpr (kLabels) copyInto(m.labels(), s.labels().data(), used);
        }
        // A sample claiming more points than the plain type holds has none: validation then drops
        // it as inconsistent (width * height != points), as it would a serialized one.
        size_t points() const
        {
            const size_t n = size_t{width_} * height_;
            return n <= kMaxPoints ? n : 0;
        }

      private:
        uint64_t generation_ = 0;          // when taken (seqlock.h)
        uint32_t width_ = 0, height_ = 0;  // as read with the header, under the seqlock
        fdds::DataReader* reader_;
        fdds::LoanableSequence<Plain> data_;
        fdds::SampleInfoSeq infos_;
        bool taken_ = false;
    };

    static std::unique_ptr<PlainLoan> take(fdds::DataReader* r)
    {
        auto loan = std::make_unique<Loan>(r);
        if (!loan->take()) return nullptr;
        return loan;
    }

    static CloudView viewOf(const void* p)
    {
        const Msg& m = *static_cast<const Msg*>(p);
        CloudView v;
        v.header = &m.header();
        v.width = m.width();
        v.height = m.height();
        v.xyz = m.xyz().data();
        v.rgb = m.rgb().data();
        if constexpr (kLabels) v.labels = m.labels().data();
        return v;
    }

    static const PlainCodec& codec()
    {
        static const PlainCodec c{plainType(), &fits, &write, &take, &viewOf, &loanSample, &prepare, &writeLoan, &toMessage};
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

// `extra`: samples beyond the history depth (a reader's samples lent to an onView callback).
template <class Qos>
bool plainQos(const Qos& port, Qos& out, int extra)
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
    out.resource_limits().max_samples = depth + extra;
    out.resource_limits().allocated_samples = depth + extra;
    // ON, not AUTOMATIC: the companion exists for data sharing; when it cannot be set up, creating
    // it fails and the port stays serialized.
    out.data_sharing().on("");
    // BEST_EFFORT on both ends, whatever the port's: between live processes data sharing loses
    // nothing a KEEP_LAST writer keeps, and a reliable writer keeps a proxy per reader. With readers
    // SIGKILLed, a restarted writer's first reliable write spun in
    // StatefulWriter::deliver_sample_to_network holding the lock its discovery needs (2 of 26 loaded
    // chaos runs hung so); a best-effort writer has no proxies. What a reader misses while it
    // matches, or takes torn, the seqlock (seqlock.h) and the serialized path make up for.
    out.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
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

bool zeroCopyAllowed(const dds::Participant& p, std::string& problem)
{
    if (p.secure() || !dds::zeroCopyFromEnvironment()) return false;
    static const std::string shm = sharedMemoryProblem("/dev/shm", kMinSharedMemory);  // once a process
    problem = shm;
    return shm.empty();
}

std::string sharedMemoryProblem(const std::string& dir, uint64_t need)
{
    struct statvfs fs{};
    if (statvfs(dir.c_str(), &fs) != 0) return fmt::format("{} cannot be read ({})", dir, std::strerror(errno));
    const uint64_t free = uint64_t{fs.f_bavail} * fs.f_frsize;
    if (free >= need) return {};
    return fmt::format("{} has {} MiB free, the zero-copy path needs {} MiB (SMX_ZERO_COPY=off turns it off "
                       "without this warning)",
                       dir, free >> 20, need >> 20);
}

std::string zeroCopyTopic(const std::string& topic)
{
    static const std::string prefix = dds::kZeroCopyTopicPrefix + machineKey();
    return prefix + (topic.rfind('/', 0) == 0 ? "" : "/") + topic;
}

bool plainWriterQos(const fdds::DataWriterQos& port, fdds::DataWriterQos& out) { return plainQos(port, out, 0); }
bool plainReaderQos(const fdds::DataReaderQos& port, fdds::DataReaderQos& out)
{
    return plainQos(port, out, kHeldLoans);
}

}  // namespace smx::detail
