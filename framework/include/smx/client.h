// The framework's client API: a DDS participant of a tool (smx::Client) and what DDS discovery tells
// it (smx::Discovery). Readers and writers on it: smx/any_topic.h; control requests: smx/control.h.
// No Fast DDS type appears here (framework/src/client.cpp wraps it).
#pragma once

#include <smx/domain.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <cstdint>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace smx {

namespace dds {
class Participant;  // smx/dds.h, the framework's own
}
namespace detail {
struct DiscoveryFeed;  // framework/src/client.cpp
}

// What discovery knows of one topic.
struct TopicInfo
{
    std::set<std::string> types;
    std::set<std::string> writers;  // GUIDs
    std::set<std::string> readers;
};

// Topics (their types, writers and readers) and participants learnt from DDS discovery. The ports'
// zero-copy companions ("smx/zc/...", the transport's plain types, not topics of a scenario) are left
// out. Filled by a Client made with ClientOptions::discovery.
class Discovery
{
  public:
    // Remote participants by GUID: their names.
    std::map<std::string, std::string> participants() const;
    std::map<std::string, TopicInfo> topics() const;
    // What discovery knows of one topic (empty when nothing yet).
    TopicInfo topic(const std::string& name) const;
    // Waits until `pred` holds on what discovery knows of the topic; false on timeout.
    bool waitFor(const std::string& name, const std::function<bool(const TopicInfo&)>& pred,
                 std::chrono::steady_clock::time_point deadline);
    // The type of a topic that has a writer, waiting up to `timeout`.
    std::optional<std::string> writerType(const std::string& topic, std::chrono::milliseconds timeout);
    // Whether `topic` is a zero-copy companion of a port (not reported).
    static bool companion(const std::string& topic);

  private:
    friend struct detail::DiscoveryFeed;
    void endpoint(const std::string& topic, const std::string& type, const std::string& guid, bool added, bool writer);
    void participant(const std::string& guid, const std::string& name, bool added);

    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::map<std::string, TopicInfo> topics_;
    std::map<std::string, std::string> participants_;
};

struct ClientOptions
{
    // A participant profile of the QoS file (dds::qosFile()); empty: Fast DDS's built-in defaults.
    std::string profile = dds::kParticipantProfile;
    // The participant's name, when given (else the profile's).
    std::string name;
    // Follow discovery (Client::discovery()).
    bool discovery = false;

    // The participant QoS in code instead of a profile (benchmarks against Fast DDS's own settings):
    // with either of these, Fast DDS's defaults with UDPv4 as the only transport, its socket buffers
    // and largest message (0: Fast DDS's), and a flow controller writers can name
    // (EndpointQos::flowController).
    struct Udp
    {
        uint32_t sendBuffer = 0, receiveBuffer = 0, maxMessage = 0;
    };
    std::optional<Udp> udpOnly;
    struct FlowController
    {
        std::string name;
        int32_t bytesPerPeriod = 0;
        uint64_t periodMs = 100;
    };
    std::optional<FlowController> flowController;

    // The default profile, following discovery.
    static ClientOptions withDiscovery()
    {
        ClientOptions o;
        o.discovery = true;
        return o;
    }
};

// A DDS participant on a domain with the smx QoS profiles, security ($SMX_SECURITY) and discovery
// servers ($SMX_DISCOVERY_SERVER) applied, as every smx process has. Throws std::runtime_error naming
// what it cannot create.
class Client
{
  public:
    explicit Client(int domain, const ClientOptions& options = {});
    ~Client();
    Client(const Client&) = delete;
    Client& operator=(const Client&) = delete;

    int domain() const;
    // Whether DDS Security is on for this participant.
    bool secure() const;
    // The participant's transports: "builtin transports", and user ones as "SHM (<n> MB segments)",
    // "UDPv4" or "other", joined by " + ".
    std::string transports() const;
    // Whether it uses Fast DDS's builtin transports (its defaults; smx's profile replaces them).
    bool builtinTransports() const;
    // The UDPv4 transports with their settings: "UDPv4 (socket buffers <s> / <r>, max message <n> B)"
    // (a buffer "OS default" when 0), others "other", joined by " + ".
    std::string userTransportDetails() const;

    // What a profile of the QoS file sets (dds::qosFile()); throws std::runtime_error naming a
    // profile that is not there.
    struct ProfileQos
    {
        bool reliable = false;
        int depth = 0;  // keep last; 0: keep all
        double heartbeatMs = 0;     // writers
        bool asynchronous = false;  // writers
    };
    ProfileQos writerProfile(const std::string& name) const;
    ProfileQos readerProfile(const std::string& name) const;
    // What discovery found; throws std::logic_error unless made with ClientOptions::discovery.
    Discovery& discovery();
    // The framework's participant under it (for framework code; tools use the classes over Client).
    dds::Participant& participant() { return *participant_; }

  private:
    std::unique_ptr<Discovery> discovery_;
    std::unique_ptr<detail::DiscoveryFeed> feed_;
    std::string flowName_;  // the flow controller's (Fast DDS keeps a pointer to it)
    std::unique_ptr<dds::Participant> participant_;  // last: goes first, before what it calls back
};

}  // namespace smx
