// smx::Client and smx::Discovery over Fast DDS (smx/client.h).
#include <smx/client.h>

#include <smx/dds.h>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/flowcontrol/FlowControllerDescriptor.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastrtps/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastrtps/rtps/writer/WriterDiscoveryInfo.h>

#include <fmt/format.h>

#include <sstream>
#include <stdexcept>

namespace smx {

namespace rtps = eprosima::fastrtps::rtps;

namespace detail {

// The participant listener that feeds a Discovery.
struct DiscoveryFeed : dds::fdds::DomainParticipantListener
{
    explicit DiscoveryFeed(Discovery& d) : discovery(d) {}
    void on_publisher_discovery(dds::fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override
    {
        const std::string topic = info.info.topicName().to_string();
        if (Discovery::companion(topic)) return;
        discovery.endpoint(topic, info.info.typeName().to_string(), guid(info.info.guid()),
                           info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER, true);
    }
    void on_subscriber_discovery(dds::fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override
    {
        const std::string topic = info.info.topicName().to_string();
        if (Discovery::companion(topic)) return;
        discovery.endpoint(topic, info.info.typeName().to_string(), guid(info.info.guid()),
                           info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER, false);
    }
    void on_participant_discovery(dds::fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override
    {
        if (info.status == rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) return;
        // Anything but discovered: removed, dropped or ignored.
        discovery.participant(guid(info.info.m_guid), info.info.m_participantName.to_string(),
                              info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT);
    }
    static std::string guid(const rtps::GUID_t& g)
    {
        std::ostringstream s;
        s << g;
        return s.str();
    }
    Discovery& discovery;
};

}  // namespace detail

bool Discovery::companion(const std::string& topic) { return topic.rfind(dds::kZeroCopyTopicPrefix, 0) == 0; }

std::map<std::string, std::string> Discovery::participants() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return participants_;
}

std::map<std::string, TopicInfo> Discovery::topics() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_;
}

TopicInfo Discovery::topic(const std::string& name) const
{
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    return it == topics_.end() ? TopicInfo{} : it->second;
}

bool Discovery::waitFor(const std::string& name, const std::function<bool(const TopicInfo&)>& pred,
                        std::chrono::steady_clock::time_point deadline)
{
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_until(lock, deadline, [&] { return pred(topics_[name]); });
}

std::optional<std::string> Discovery::writerType(const std::string& topic, std::chrono::milliseconds timeout)
{
    const bool found = waitFor(
        topic, [](const TopicInfo& t) { return !t.writers.empty() && !t.types.empty(); },
        std::chrono::steady_clock::now() + timeout);
    if (!found) return std::nullopt;
    return *this->topic(topic).types.begin();
}

void Discovery::endpoint(const std::string& topic, const std::string& type, const std::string& guid, bool added,
                         bool writer)
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        TopicInfo& t = topics_[topic];
        t.types.insert(type);
        auto& set = writer ? t.writers : t.readers;
        if (added) {
            set.insert(guid);
        } else {
            set.erase(guid);
        }
    }
    cv_.notify_all();
}

void Discovery::participant(const std::string& guid, const std::string& name, bool added)
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (added) {
            participants_[guid] = name;
        } else {
            participants_.erase(guid);
        }
    }
    cv_.notify_all();
}

Client::Client(int domain, const ClientOptions& o)
{
    if (o.discovery) {
        discovery_ = std::make_unique<Discovery>();
        feed_ = std::make_unique<detail::DiscoveryFeed>(*discovery_);
    }
    if (!o.udpOnly && !o.flowController) {
        participant_ = std::make_unique<dds::Participant>(domain, o.profile, feed_.get(), dds::fdds::StatusMask::none(),
                                                          o.name);
        return;
    }
    namespace frtps = eprosima::fastdds::rtps;
    dds::fdds::DomainParticipantQos q;  // Fast DDS's defaults
    if (!o.name.empty()) q.name(o.name);
    if (o.udpOnly) {
        q.transport().use_builtin_transports = false;
        auto udp = std::make_shared<frtps::UDPv4TransportDescriptor>();
        if (o.udpOnly->sendBuffer) udp->sendBufferSize = o.udpOnly->sendBuffer;
        if (o.udpOnly->receiveBuffer) udp->receiveBufferSize = o.udpOnly->receiveBuffer;
        if (o.udpOnly->maxMessage) udp->maxMessageSize = o.udpOnly->maxMessage;
        q.transport().user_transports.push_back(udp);
    }
    if (o.flowController) {
        flowName_ = o.flowController->name;
        auto fc = std::make_shared<frtps::FlowControllerDescriptor>();
        fc->name = flowName_.c_str();
        fc->max_bytes_per_period = o.flowController->bytesPerPeriod;
        fc->period_ms = o.flowController->periodMs;
        q.flow_controllers().push_back(fc);
    }
    participant_ = std::make_unique<dds::Participant>(domain, q, feed_.get());
}

Client::~Client() { participant_.reset(); }

int Client::domain() const { return participant_->domain(); }

bool Client::secure() const { return participant_->secure(); }

std::string Client::transports() const
{
    namespace frtps = eprosima::fastdds::rtps;
    const auto& t = participant_->get()->get_qos().transport();
    std::string s;
    if (t.use_builtin_transports) s = "builtin transports";
    for (const auto& d : t.user_transports) {
        if (!s.empty()) s += " + ";
        if (auto* shm = dynamic_cast<frtps::SharedMemTransportDescriptor*>(d.get())) {
            s += fmt::format("SHM ({} MB segments)", shm->segment_size() / (1 << 20));
        } else if (dynamic_cast<frtps::UDPv4TransportDescriptor*>(d.get())) {
            s += "UDPv4";
        } else {
            s += "other";
        }
    }
    return s;
}

std::string Client::userTransportDetails() const
{
    namespace frtps = eprosima::fastdds::rtps;
    auto kB = [](uint32_t bytes) { return bytes ? fmt::format("{} kB", bytes / 1024) : std::string("OS default"); };
    std::string s;
    for (const auto& d : participant_->get()->get_qos().transport().user_transports) {
        if (!s.empty()) s += " + ";
        if (auto* udp = dynamic_cast<frtps::UDPv4TransportDescriptor*>(d.get()))
            s += fmt::format("UDPv4 (socket buffers {} / {}, max message {} B)", kB(udp->sendBufferSize),
                             kB(udp->receiveBufferSize), udp->maxMessageSize);
        else
            s += "other";
    }
    return s;
}

Client::ProfileQos Client::writerProfile(const std::string& name) const
{
    const auto w = participant_->writerQos(name);
    const auto hb = w.reliable_writer_qos().times.heartbeatPeriod;
    ProfileQos p;
    p.reliable = w.reliability().kind == dds::fdds::RELIABLE_RELIABILITY_QOS;
    p.depth = w.history().kind == dds::fdds::KEEP_ALL_HISTORY_QOS ? 0 : w.history().depth;
    p.heartbeatMs = hb.seconds * 1000.0 + hb.nanosec / 1e6;
    p.asynchronous = w.publish_mode().kind == dds::fdds::ASYNCHRONOUS_PUBLISH_MODE;
    return p;
}

Client::ProfileQos Client::readerProfile(const std::string& name) const
{
    const auto r = participant_->readerQos(name);
    ProfileQos p;
    p.reliable = r.reliability().kind == dds::fdds::RELIABLE_RELIABILITY_QOS;
    p.depth = r.history().kind == dds::fdds::KEEP_ALL_HISTORY_QOS ? 0 : r.history().depth;
    return p;
}

bool Client::builtinTransports() const { return participant_->get()->get_qos().transport().use_builtin_transports; }

Discovery& Client::discovery()
{
    if (!discovery_) throw std::logic_error("smx::Client::discovery(): the client was made without discovery");
    return *discovery_;
}

}  // namespace smx
