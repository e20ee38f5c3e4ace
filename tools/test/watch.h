// Arrivals of one topic from the moment a watch starts: the time of each, the sequence field per
// header.source, and which met the conditions. Read by `wait`, `expect` and `watch` steps.
#pragma once

#include "context.h"

#include <smx/any_topic.h>

#include <yaml-cpp/yaml.h>

#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace smx::test {

struct WatchSpec
{
    std::string topic;
    std::string sequence = "header.seq"; // the field whose values must have no gap and no repeat
    YAML::Node where;                    // map path -> condition: only matching arrivals count
    YAML::Node every;                    // map path -> condition: every arrival must meet it
};

struct WatchStats
{
    size_t received = 0;   // every message
    size_t count = 0;      // those meeting `where`
    double maxGapS = 0;    // largest time between two counted arrivals
    std::string gapWhere;  // between which sequence numbers, when
    size_t missing = 0, duplicates = 0;
    std::string missingList, duplicateList; // the first ones
    std::string firstMismatch;              // the first arrival against `every`, or a codec error
    std::string sequences;                  // "source seq a..b" per source
};

class Watch
{
  public:
    Watch(Context& ctx, WatchSpec spec, const msg::MessageType& type);
    ~Watch();
    const WatchSpec& spec() const { return spec_; }

    WatchStats stats() const;
    // Waits until `done(stats())` or `deadline` (woken by every arrival).
    bool waitFor(const std::function<bool(const WatchStats&)>& done, Clock::time_point deadline, std::string* why);
    // Waits until the reader has matched `n` writers.
    bool waitMatched(int n, Clock::time_point deadline, std::string* why);
    int matched() const;

  private:
    struct Arrival
    {
        double t;            // s since the watch started
        std::string source;  // header.source
        std::optional<uint64_t> seq;
    };
    void onSample(const void* sample);
    WatchStats statsLocked() const;
    YAML::Node field(const std::vector<uint8_t>& cdr, const void* sample, const std::string& path) const;

    Context& ctx_;
    WatchSpec spec_;
    const msg::MessageType& type_;
    bool needCdr_ = false;
    Clock::time_point start_ = Clock::now();
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    std::vector<Arrival> arrivals_;
    size_t received_ = 0;
    std::string firstMismatch_;
    int matched_ = 0;
    std::unique_ptr<AnyReader> reader_; // last: its callbacks use the above
};

}  // namespace smx::test
