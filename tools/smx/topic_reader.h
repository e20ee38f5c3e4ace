// Learning topics from DDS discovery, and reading any smx type from a topic: shared by `smx topic`
// and `smx_view` (which `smx view` runs, so that OpenCV stays out of `smx`).
#pragma once

#include <smx/dds.h>

#include <smx/msg/types.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastrtps/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastrtps/rtps/writer/WriterDiscoveryInfo.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <string>

namespace smx::cli {

namespace rtps = eprosima::fastrtps::rtps;

struct TopicInfo
{
    std::set<std::string> types;
    std::set<std::string> writers;  // GUIDs
    std::set<std::string> readers;
};

// Learns topics, their types and endpoints from DDS discovery. The ports' zero-copy companions
// ("smx/zc/...", plain types of the transport, not topics of a scenario) are left out.
class Discovery : public dds::fdds::DomainParticipantListener
{
  public:
    void on_publisher_discovery(dds::fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override
    {
        if (companion(info.info.topicName().to_string())) return;
        update(info.info.topicName().to_string(), info.info.typeName().to_string(), guid(info.info.guid()),
               info.status == rtps::WriterDiscoveryInfo::DISCOVERED_WRITER, true);
    }
    void on_subscriber_discovery(dds::fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override
    {
        if (companion(info.info.topicName().to_string())) return;
        update(info.info.topicName().to_string(), info.info.typeName().to_string(), guid(info.info.guid()),
               info.status == rtps::ReaderDiscoveryInfo::DISCOVERED_READER, false);
    }
    static bool companion(const std::string& topic) { return topic.rfind(dds::kZeroCopyTopicPrefix, 0) == 0; }
    void on_participant_discovery(dds::fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override
    {
        const std::string id = guid(info.info.m_guid);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
                participants_[id] = info.info.m_participantName.to_string();
            } else if (info.status != rtps::ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT) {
                participants_.erase(id);  // removed, dropped or ignored
            }
        }
        cv_.notify_all();
    }
    // Remote participants by GUID: their names.
    std::map<std::string, std::string> participants() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return participants_;
    }
    std::map<std::string, TopicInfo> topics() const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return topics_;
    }
    // What discovery knows of one topic (empty when nothing yet).
    TopicInfo topic(const std::string& name) const
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = topics_.find(name);
        return it == topics_.end() ? TopicInfo{} : it->second;
    }
    // Waits until `pred` holds on what discovery knows of the topic; false on timeout.
    bool waitFor(const std::string& name, const std::function<bool(const TopicInfo&)>& pred,
                 std::chrono::steady_clock::time_point deadline)
    {
        std::unique_lock<std::mutex> lock(mutex_);
        return cv_.wait_until(lock, deadline, [&] { return pred(topics_[name]); });
    }
    // The type of a topic that has a writer, waiting up to `timeout`.
    std::optional<std::string> writerType(const std::string& topic, std::chrono::milliseconds timeout)
    {
        const bool found = waitFor(
            topic, [](const TopicInfo& t) { return !t.writers.empty() && !t.types.empty(); },
            std::chrono::steady_clock::now() + timeout);
        if (!found) return std::nullopt;
        return *this->topic(topic).types.begin();
    }

  private:
    static std::string guid(const rtps::GUID_t& g)
    {
        std::ostringstream s;
        s << g;
        return s.str();
    }
    void update(const std::string& topic, const std::string& type, const std::string& id, bool added, bool writer)
    {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            TopicInfo& t = topics_[topic];
            t.types.insert(type);
            auto& set = writer ? t.writers : t.readers;
            if (added) {
                set.insert(id);
            } else {
                set.erase(id);
            }
        }
        cv_.notify_all();
    }
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::map<std::string, TopicInfo> topics_;
    std::map<std::string, std::string> participants_;
};

// A reader of any smx type on a topic, calling `fn` on a DDS thread for every sample.
class AnyReader : public dds::fdds::DataReaderListener
{
  public:
    AnyReader(dds::Participant& p, const std::string& topic, const msg::MessageType& type,
              std::function<void(const void*)> fn, const std::string& profile = dds::kReaderProfile)
        : participant_(p), type_(type), sample_(type.create()), fn_(std::move(fn))
    {
        reader_ = participant_.createReader(topic, type, profile, this);
    }
    ~AnyReader() override
    {
        {
            // A callback under way finishes first; none starts after this.
            std::lock_guard<std::mutex> lock(mutex_);
            detached_ = true;
        }
        reader_->set_listener(nullptr);
        participant_.deleteReader(reader_);
        type_.destroy(sample_);
    }
    void on_data_available(dds::fdds::DataReader* r) override
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (detached_) return;
        dds::fdds::SampleInfo info;
        while (r->take_next_sample(sample_, &info) == dds::ReturnCode_t::RETCODE_OK) {
            if (info.valid_data) fn_(sample_);
        }
    }

  private:
    std::mutex mutex_;
    bool detached_ = false;
    dds::Participant& participant_;
    const msg::MessageType& type_;
    void* sample_;
    std::function<void(const void*)> fn_;
    dds::fdds::DataReader* reader_ = nullptr;
};

}  // namespace smx::cli
