// The status and log publisher of a host (private): each component's ComponentStatus on
// smx/monitor/status, every second and on every change, with the stall watchdog (a callback past
// its deadline is reported `stalled`), and every log line of its components as a LogRecord on
// smx/monitor/log. SMX_MONITORING=off: neither (smx_bench_monitor's baseline).
#pragma once

#include "runner.h"

#include <smx/any_topic.h>
#include <smx/process_stats.h>
#include <smx/scenario.h>

#include <smx/msg/types.h>

#include <spdlog/sinks/sink.h>

#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace smx::detail {

class DdsLogSink;

class HostStatus
{
  public:
    using Runners = std::vector<std::unique_ptr<ComponentRunner>>;
    // `runners` are the host's, which outlive this.
    HostStatus(dds::Participant& participant, const Scenario& scenario, std::string process, const Runners& runners);
    ~HostStatus();

    // The sink that makes the components' log lines LogRecords.
    std::shared_ptr<spdlog::sinks::sink> logSink() const;
    // One component's status now (`periodic`: the 1 Hz one, which closes the rate window).
    void publish(ComponentRunner& r, bool periodic);
    // The 1 Hz statuses and the watchdog, on a thread of their own, until stopLoop().
    void startLoop();
    void stopLoop();
    // No more log records (before the components' loggers go).
    void detachLog();
    // Deletes the writers; no status is published after it.
    void closeWriters();

  private:
    void loop();
    // The reported state and, when stalled, why.
    std::string stallOf(ComponentRunner& r, std::string* why) const;
    void checkStalls();

    const Scenario& scenario_;
    std::string process_;
    const Runners& runners_;
    std::unique_ptr<Writer<msg::ComponentStatus>> statusWriter_;
    std::unique_ptr<Writer<msg::LogRecord>> logWriter_;
    std::shared_ptr<DdsLogSink> logSink_;
    std::mutex statusMutex_;
    uint64_t statusSeq_ = 0;
    ProcessSample lastSample_ = sampleProcess();
    double cpu_ = 0;
    std::map<ComponentRunner*, double> stalled_;  // runner -> seconds its callback had run when reported
    std::mutex stopMutex_;
    std::condition_variable stopCv_;
    bool stopping_ = false;
    std::thread thread_;
};

}  // namespace smx::detail
