// The domain, the reserved topics, the QoS profile names and the settings read from the environment:
// what tools and the framework share, without Fast DDS types (those are in smx/dds.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smx::dds {

// Profile names in config/dds/smx_qos.xml.
inline constexpr const char* kParticipantProfile = "smx_participant";
inline constexpr const char* kWriterProfile = "smx_writer";
inline constexpr const char* kReaderProfile = "smx_reader";
inline constexpr const char* kStatusWriterProfile = "smx_status_writer";
inline constexpr const char* kStatusReaderProfile = "smx_status_reader";
// Not a profile of the file: Fast DDS's own participant QoS (builtin transports), whatever default
// profile a QoS file loaded in this process set (an empty profile name gets that default).
inline constexpr const char* kFastDdsOwnParticipantQos = "<Fast DDS's own defaults>";

// Reserved topics.
inline constexpr const char* kStatusTopic = "smx/monitor/status";
inline constexpr const char* kLogTopic = "smx/monitor/log";
inline constexpr const char* kControlTopic = "smx/control";
inline constexpr const char* kControlReplyTopic = "smx/control/reply";
// Prefix of the ports' zero-copy companion topics (framework/src/plain_path.h).
inline constexpr const char* kZeroCopyTopicPrefix = "smx/zc/";

// The QoS file: $SMX_QOS_FILE, else config/dds/smx_qos.xml of the source tree. Loaded once per
// process; throws std::runtime_error naming the file when it cannot be loaded.
const std::string& qosFile();
void loadQosProfiles();

// Whether the QoS file has a data_reader (input) or data_writer profile of that name.
bool hasProfile(const std::string& name, bool reader);

// --domain, else $SMX_DOMAIN, else the scenario's `domain:`, else 0.
int resolveDomain(std::optional<int> cli, std::optional<int> scenario);

// DDS Security (Fast DDS's built-in plugins: PKI-DH authentication, Access-Permissions, AES-GCM-GMAC):
// on when $SMX_SECURITY names a directory made by config/security/smx-security.sh; the participant
// then proves the identity $SMX_IDENTITY (default "monitor"), with <dir>/identities/<identity>/
// {cert.pem, key.pem, permissions.p7s}, <dir>/ca.pem and <dir>/governance.p7s. Empty when off; throws
// std::runtime_error naming a missing file.
struct Security
{
    std::string dir, identity;
    bool on() const { return !dir.empty(); }
};
Security securityFromEnvironment();
// The participant properties that turn security on for `s` (checks that the files exist).
std::vector<std::pair<std::string, std::string>> securityProperties(const Security& s);

// Discovery through Fast DDS discovery servers (`fast-discovery-server -i <id> [-l ip] [-p port]`,
// Debian's fastdds-tools) instead of multicast: on when $SMX_DISCOVERY_SERVER is "ip[:port];..." (the
// n-th entry the server with id n, port default 11811), for every participant smx creates from its
// profile (hosts as CLIENT, tools and agents as SUPER_CLIENT, which learn every endpoint). Empty: off.
std::string discoveryServerFromEnvironment();
// The zero-copy path of PointCloud and LabeledPointCloud ports between processes of one machine
// (Fast DDS data sharing): on when $SMX_ZERO_COPY is unset, empty, 1, on, true or yes; off when it is
// 0, off, false or no; throws std::runtime_error naming any other value.
bool zeroCopyFromEnvironment();

// Shared memory that Fast DDS left behind in `dir` for processes that died without deleting their
// entities (SIGKILL, a crash): data-sharing pools "fast_datasharing_*" (a VGA cloud writer's is 23 or
// 29 MB) that no process of this PID namespace maps, and transport segments "fastrtps_<16 hex>" whose
// "_el" lock no process holds (the rule of Fast DDS's `fastdds shm clean`). Files changed within the
// last `minAgeS` seconds are left (a pool between its creation and its mapping). Removes them and
// says how many and how much; `smx host` does this when it starts.
struct StaleSharedMemory
{
    size_t files = 0;
    uint64_t bytes = 0;
};
StaleSharedMemory removeStaleSharedMemory(const std::string& dir = "/dev/shm", double minAgeS = 5);

// The participant name prefix of every `smx host` (monitors count the hosts they discover by it).
inline const std::string kHostParticipantPrefix = "smx host ";

// Throws std::runtime_error naming a discovery server list ($SMX_DISCOVERY_SERVER) it cannot read.
void checkDiscoveryServers(const std::string& list);

// Writes out what Fast DDS's log thread holds (its own error lines), so that a message printed after
// this comes after them.
void flushDdsLog();

}  // namespace smx::dds
