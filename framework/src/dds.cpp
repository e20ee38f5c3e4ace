#include <smx/dds.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <unistd.h>
#include <fstream>
#include <stdexcept>

namespace smx::dds {


const std::string& qosFile()
{
    static const std::string file = [] {
        const char* env = std::getenv("SMX_QOS_FILE");
        return std::string(env && *env ? env : SMX_SOURCE_DIR "/config/dds/smx_qos.xml");
    }();
    return file;
}

void loadQosProfiles()
{
    static std::once_flag once;
    std::call_once(once, [] {
        const std::string& file = qosFile();
        if (!std::ifstream(file).good()) throw std::runtime_error(file + ": QoS profile file not found");
        if (fdds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(file) != ReturnCode_t::RETCODE_OK) {
            throw std::runtime_error(file + ": cannot load the DDS QoS profiles (see Fast DDS's message above)");
        }
        msg::registerTypeObjects();
    });
}

bool hasProfile(const std::string& name, bool reader)
{
    loadQosProfiles();
    namespace xml = eprosima::fastrtps::xmlparser;
    if (reader) {
        eprosima::fastrtps::SubscriberAttributes a;
        return xml::XMLProfileManager::fillSubscriberAttributes(name, a, false) == xml::XMLP_ret::XML_OK;
    }
    eprosima::fastrtps::PublisherAttributes a;
    return xml::XMLProfileManager::fillPublisherAttributes(name, a, false) == xml::XMLP_ret::XML_OK;
}

int resolveDomain(std::optional<int> cli, std::optional<int> scenario)
{
    if (cli) return *cli;
    if (const char* env = std::getenv("SMX_DOMAIN"); env && *env) {
        char* end = nullptr;
        long d = std::strtol(env, &end, 10);
        if (*end != '\0' || d < 0 || d > 232) throw std::runtime_error(std::string("SMX_DOMAIN='") + env + "' is not a domain id 0..232");
        return static_cast<int>(d);
    }
    return scenario.value_or(0);
}

std::string discoveryServerFromEnvironment()
{
    const char* v = std::getenv("SMX_DISCOVERY_SERVER");
    return v ? v : "";
}

void useDiscoveryServers(fdds::DomainParticipantQos& qos, const std::string& list, bool superClient)
{
    namespace rtps = eprosima::fastrtps::rtps;
    auto& d = qos.wire_protocol().builtin.discovery_config;
    rtps::RemoteServerList_t servers;
    // Fast DDS's own parser of ROS_DISCOVERY_SERVER: "ip[:port];ip[:port]...", the position is the
    // server's id (`fast-discovery-server -i <id>`), whose GUID prefix the client must know.
    if (!rtps::load_environment_server_info(list, servers) || servers.empty()) {
        throw std::runtime_error("SMX_DISCOVERY_SERVER='" + list +
                                 "' is not a list of discovery servers 'ip[:port];...' (the n-th entry is the "
                                 "server started with fast-discovery-server -i n; port default 11811)");
    }
    d.discoveryProtocol = superClient ? rtps::DiscoveryProtocol_t::SUPER_CLIENT : rtps::DiscoveryProtocol_t::CLIENT;
    d.m_DiscoveryServers = servers;
}

void checkDiscoveryServers(const std::string& list)
{
    fdds::DomainParticipantQos qos;
    useDiscoveryServers(qos, list, false);
}

void flushDdsLog() { fdds::Log::Flush(); }

bool zeroCopyFromEnvironment()
{
    const char* v = std::getenv("SMX_ZERO_COPY");
    if (!v || !*v) return true;  // on unless turned off
    const std::string s(v);
    if (s == "1" || s == "on" || s == "true" || s == "yes") return true;
    if (s == "0" || s == "off" || s == "false" || s == "no") return false;
    throw std::runtime_error("SMX_ZERO_COPY='" + s + "': expected on or off (also 1/0, true/false, yes/no)");
}

Security securityFromEnvironment()
{
    Security s;
    if (const char* dir = std::getenv("SMX_SECURITY"); dir && *dir) s.dir = dir;
    const char* id = std::getenv("SMX_IDENTITY");
    s.identity = id && *id ? id : "monitor";
    return s;
}

std::vector<std::pair<std::string, std::string>> securityProperties(const Security& s)
{
    if (!s.on()) return {};
    const std::string id = s.dir + "/identities/" + s.identity;
    auto need = [&](const std::string& file) {
        if (!std::ifstream(file).good()) {
            throw std::runtime_error("SMX_SECURITY=" + s.dir + ", identity '" + s.identity + "': " + file +
                                     " not found (make it with config/security/smx-security.sh <scenario> " + s.dir +
                                     ")");
        }
        return "file://" + file;
    };
    const std::string ca = need(s.dir + "/ca.pem");
    return {
        {"dds.sec.auth.plugin", "builtin.PKI-DH"},
        {"dds.sec.auth.builtin.PKI-DH.identity_ca", ca},
        {"dds.sec.auth.builtin.PKI-DH.identity_certificate", need(id + "/cert.pem")},
        {"dds.sec.auth.builtin.PKI-DH.private_key", need(id + "/key.pem")},
        {"dds.sec.access.plugin", "builtin.Access-Permissions"},
        {"dds.sec.access.builtin.Access-Permissions.permissions_ca", ca},
        {"dds.sec.access.builtin.Access-Permissions.governance", need(s.dir + "/governance.p7s")},
        {"dds.sec.access.builtin.Access-Permissions.permissions", need(id + "/permissions.p7s")},
        {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
    };
}

namespace {

// The participant id, which fixes the participant's ports (and shared-memory ports): from the process
// id, not Fast DDS's lowest free one. A host restarted after SIGKILL otherwise gets the id of the host it
// replaces, whose shared-memory port was left in an inconsistent state by the kill; the others then
// never discovered it (restart_after_kill failed 3 of 15 runs: a known Fast DDS 2.x problem with
// crashed processes' shared-memory ports). Ports stay within the domain's range and below 65536
// (RTPS: 7400 + 250 domain + 10 + 2 id); Fast DDS moves on to free ports when these are taken.
int participantIdFor(int domain)
{
    // Several participants of one process (tests, tools) get successive ids: an id is part of the GUID
    // prefix, which must differ between them.
    static std::atomic<int> created{0};
    const int room = (65535 - 7400 - 250 * domain - 11) / 2;
    const int ids = std::max(1, std::min(120, room + 1));
    return static_cast<int>((::getpid() + created++) % ids);
}

} // namespace

Participant::Participant(int domain, const std::string& profile, fdds::DomainParticipantListener* listener,
                         fdds::StatusMask mask, const std::string& name)
    : domain_(domain)
{
    auto* factory = fdds::DomainParticipantFactory::get_instance();
    if (profile.empty()) {
        msg::registerTypeObjects();
        participant_ = factory->create_participant(domain, fdds::PARTICIPANT_QOS_DEFAULT, listener, mask);
    } else if (profile == kFastDdsOwnParticipantQos) {
        msg::registerTypeObjects();
        participant_ = factory->create_participant(domain, fdds::DomainParticipantQos(), listener, mask);
    } else {
        loadQosProfiles();
        fdds::DomainParticipantQos qos;
        if (factory->get_participant_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK) {
            throw std::runtime_error("no participant profile '" + profile + "' in " + qosFile());
        }
        if (!name.empty()) qos.name(name);
        qos.wire_protocol().participant_id = participantIdFor(domain);
        for (const auto& [key, value] : securityProperties(securityFromEnvironment())) {
            qos.properties().properties().emplace_back(key, value);
            secure_ = true;
        }
        // Hosts are plain clients (the server tells them about the endpoints that match theirs); every
        // other participant (monitor, topic, record, agent, tests) a super client that learns them all.
        if (const std::string servers = discoveryServerFromEnvironment(); !servers.empty())
            useDiscoveryServers(qos, servers, name.rfind(kHostParticipantPrefix, 0) != 0);
        participant_ = factory->create_participant(domain, qos, listener, mask);
    }
    if (!participant_) {
        const Security sec = securityFromEnvironment();
        throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain) +
                                 " with profile '" + profile + "' of " + qosFile() +
                                 (sec.on() ? " and security " + sec.dir + " as '" + sec.identity +
                                                 "' (see Fast DDS's message above: a certificate, key or signed "
                                                 "document that does not verify?)"
                                           : std::string()));
    }
    createPublisherAndSubscriber();
}

Participant::Participant(int domain, const fdds::DomainParticipantQos& qos, fdds::DomainParticipantListener* listener)
    : domain_(domain)
{
    msg::registerTypeObjects();
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(domain, qos, listener,
                                                                                     fdds::StatusMask::none());
    if (!participant_)
        throw std::runtime_error("cannot create a DDS participant on domain " + std::to_string(domain) +
                                 " with the QoS given in code");
    createPublisherAndSubscriber();
}

void Participant::createPublisherAndSubscriber()
{
    publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    if (!publisher_ || !subscriber_) throw std::runtime_error("cannot create a DDS publisher or subscriber");
}

Participant::~Participant()
{
    if (!participant_) return;
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

fdds::Topic* Participant::topic(const std::string& name, const msg::MessageType& type)
{
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(name);
    if (it != topics_.end()) {
        if (it->second.first->get_type_name() != type.name) {
            throw std::runtime_error("topic '" + name + "' is already used with type " +
                                     it->second.first->get_type_name() + ", not " + type.name);
        }
        ++it->second.second;
        return it->second.first;
    }
    if (!participant_->find_type(type.name).get()) {
        fdds::TypeSupport support(type.makeTopicType());
        if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
            throw std::runtime_error("cannot register type " + type.name);
        }
    }
    fdds::Topic* t = participant_->create_topic(name, type.name, fdds::TOPIC_QOS_DEFAULT);
    if (!t) throw std::runtime_error("cannot create topic '" + name + "' of type " + type.name);
    topics_[name] = {t, 1};
    return t;
}

void Participant::release(const fdds::TopicDescription* t)
{
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = topics_.find(t->get_name());
    if (it == topics_.end()) return;
    if (--it->second.second == 0) {
        participant_->delete_topic(it->second.first);
        topics_.erase(it);
    }
}

fdds::DataWriter* Participant::createWriter(const std::string& topicName, const msg::MessageType& type,
                                            const std::string& profile, fdds::DataWriterListener* listener)
{
    return createWriter(topicName, type, writerQos(profile), listener);  // a profile not in the file: said there
}

fdds::DataReader* Participant::createReader(const std::string& topicName, const msg::MessageType& type,
                                            const std::string& profile, fdds::DataReaderListener* listener)
{
    return createReader(topicName, type, readerQos(profile), listener);
}

fdds::DataWriter* Participant::createWriter(const std::string& topicName, const msg::MessageType& type,
                                            const fdds::DataWriterQos& qos, fdds::DataWriterListener* listener)
{
    fdds::Topic* t = topic(topicName, type);
    auto mask = listener ? fdds::StatusMask::publication_matched() : fdds::StatusMask::none();
    fdds::DataWriter* w = publisher_->create_datawriter(t, qos, listener, mask);
    if (!w) {
        release(t);
        throw std::runtime_error("cannot create a DDS writer on '" + topicName + "' of type " + type.name);
    }
    return w;
}

fdds::DataReader* Participant::createReader(const std::string& topicName, const msg::MessageType& type,
                                            const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener)
{
    fdds::Topic* t = topic(topicName, type);
    auto mask = listener ? fdds::StatusMask::data_available() << fdds::StatusMask::subscription_matched()
                         : fdds::StatusMask::none();
    fdds::DataReader* r = subscriber_->create_datareader(t, qos, listener, mask);
    if (!r) {
        release(t);
        throw std::runtime_error("cannot create a DDS reader on '" + topicName + "' of type " + type.name);
    }
    return r;
}

fdds::DataWriterQos Participant::writerQos(const std::string& profile) const
{
    fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
    if (!profile.empty() && publisher_->get_datawriter_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
        throw std::runtime_error("no data_writer profile '" + profile + "' in " + qosFile());
    return qos;
}

fdds::DataReaderQos Participant::readerQos(const std::string& profile) const
{
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
    if (!profile.empty() && subscriber_->get_datareader_qos_from_profile(profile, qos) != ReturnCode_t::RETCODE_OK)
        throw std::runtime_error("no data_reader profile '" + profile + "' in " + qosFile());
    return qos;
}

void Participant::deleteWriter(fdds::DataWriter* w)
{
    if (!w) return;
    w->set_listener(nullptr);  // no callback into its owner while (and after) it goes
    fdds::Topic* t = w->get_topic();
    publisher_->delete_datawriter(w);
    release(t);
}

void Participant::deleteReader(fdds::DataReader* r)
{
    if (!r) return;
    r->set_listener(nullptr);
    const fdds::TopicDescription* t = r->get_topicdescription();
    subscriber_->delete_datareader(r);
    release(t);
}

}  // namespace smx::dds
