// Thin ownership helpers over Fast DDS, for the framework's own use (tools use smx/client.h). QoS
// comes from XML profiles (config/dds/), not code.
#pragma once

#include <smx/domain.h>
#include <smx/msg/registry.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smx::dds {

namespace fdds = eprosima::fastdds::dds;
using ReturnCode_t = eprosima::fastrtps::types::ReturnCode_t;

// Makes `qos` a client of the servers in `list`; throws std::runtime_error naming a list it cannot read.
void useDiscoveryServers(fdds::DomainParticipantQos& qos, const std::string& list, bool superClient);

// A participant with one publisher and one subscriber, owning every entity it creates.
class Participant
{
  public:
    // `profile` empty: Fast DDS's built-in defaults (for benchmarks against raw Fast DDS).
    // `name`, when given, replaces the profile's participant name (hosts: "smx host <process>").
    explicit Participant(int domain, const std::string& profile = kParticipantProfile,
                         fdds::DomainParticipantListener* listener = nullptr,
                         fdds::StatusMask mask = fdds::StatusMask::none(), const std::string& name = {});
    // With the participant QoS given in code (benchmarks against Fast DDS's own settings).
    Participant(int domain, const fdds::DomainParticipantQos& qos, fdds::DomainParticipantListener* listener);
    ~Participant();
    Participant(const Participant&) = delete;
    Participant& operator=(const Participant&) = delete;

    // `profile` empty: default QoS.
    fdds::DataWriter* createWriter(const std::string& topic, const msg::MessageType& type,
                                   const std::string& profile = kWriterProfile,
                                   fdds::DataWriterListener* listener = nullptr);
    fdds::DataReader* createReader(const std::string& topic, const msg::MessageType& type,
                                   const std::string& profile = kReaderProfile,
                                   fdds::DataReaderListener* listener = nullptr);
    // With QoS given in code (the zero-copy companions of ports, derived from a port's profile).
    fdds::DataWriter* createWriter(const std::string& topic, const msg::MessageType& type,
                                   const fdds::DataWriterQos& qos, fdds::DataWriterListener* listener);
    fdds::DataReader* createReader(const std::string& topic, const msg::MessageType& type,
                                   const fdds::DataReaderQos& qos, fdds::DataReaderListener* listener);
    // A profile's QoS; throws std::runtime_error naming a profile that is not in the QoS file.
    fdds::DataWriterQos writerQos(const std::string& profile) const;
    fdds::DataReaderQos readerQos(const std::string& profile) const;
    // Each clears the endpoint's listener first; a null endpoint is nothing to delete.
    void deleteWriter(fdds::DataWriter* w);
    void deleteReader(fdds::DataReader* r);

    fdds::DomainParticipant* get() const { return participant_; }
    int domain() const { return domain_; }
    // Whether DDS Security is on for this participant ($SMX_SECURITY).
    bool secure() const { return secure_; }

  private:
    void createPublisherAndSubscriber();
    fdds::Topic* topic(const std::string& name, const msg::MessageType& type);
    void release(const fdds::TopicDescription* t);

    int domain_;
    bool secure_ = false;
    fdds::DomainParticipant* participant_ = nullptr;
    fdds::Publisher* publisher_ = nullptr;
    fdds::Subscriber* subscriber_ = nullptr;
    std::mutex mutex_;
    std::map<std::string, std::pair<fdds::Topic*, int>> topics_;
};

}  // namespace smx::dds
