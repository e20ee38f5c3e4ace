// The status and log publisher of a host: see host_status.h.
#include "host_status.h"

#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>

#include <chrono>
#include <cstdlib>
#include <unistd.h>

namespace smx::detail {

namespace {

std::string hostName()
{
    char buf[256] = {};
    gethostname(buf, sizeof(buf) - 1);
    return buf;
}

// The invalid samples of a port by the rule they broke, as the status's key/value list.
void addInvalidKinds(msg::PortStatus& ps, const std::map<std::string, uint64_t>& kinds)
{
    for (const auto& [kind, n] : kinds) {
        msg::KeyValue kv;
        kv.key(kind);
        kv.value(std::to_string(n));
        ps.invalid_kinds().push_back(kv);
    }
}

}  // namespace

// Every log line of a host also goes out as a LogRecord on smx/monitor/log.
class DdsLogSink : public spdlog::sinks::base_sink<std::mutex>
{
  public:
    DdsLogSink(Writer<msg::LogRecord>* writer, std::string process) : writer_(writer), process_(std::move(process)) {}
    void detach()
    {
        std::lock_guard<std::mutex> lock(mutex_);
        writer_ = nullptr;
    }

  protected:
    void sink_it_(const spdlog::details::log_msg& m) override
    {
        if (!writer_) return;
        msg::LogRecord r;
        r.header().source(std::string(m.logger_name.data(), m.logger_name.size()));
        r.header().seq(++seq_);
        r.header().stamp_ns(msg::nowNs());
        r.component_name(r.header().source());
        r.process(process_);
        r.level(static_cast<int32_t>(m.level));
        r.message(std::string(m.payload.data(), m.payload.size()));
        writer_->write(r);
    }
    void flush_() override {}

  private:
    Writer<msg::LogRecord>* writer_;
    std::string process_;
    uint64_t seq_ = 0;
};

HostStatus::HostStatus(dds::Participant& participant, const Scenario& scenario, std::string process,
                       const Runners& runners)
    : scenario_(scenario), process_(std::move(process)), runners_(runners)
{
    const char* monitoring = std::getenv("SMX_MONITORING");
    if (!(monitoring && std::string(monitoring) == "off")) {
        statusWriter_ =
            std::make_unique<Writer<msg::ComponentStatus>>(participant, dds::kStatusTopic, dds::kStatusWriterProfile);
        logWriter_ = std::make_unique<Writer<msg::LogRecord>>(participant, dds::kLogTopic, dds::kWriterProfile);
    }
    logSink_ = std::make_shared<DdsLogSink>(logWriter_.get(), process_);
}

HostStatus::~HostStatus() { stopLoop(); }

std::shared_ptr<spdlog::sinks::sink> HostStatus::logSink() const { return logSink_; }

void HostStatus::startLoop()
{
    thread_ = std::thread([this] { loop(); });
}

void HostStatus::stopLoop()
{
    {
        std::lock_guard<std::mutex> lock(stopMutex_);
        stopping_ = true;
    }
    stopCv_.notify_all();
    if (thread_.joinable()) thread_.join();
}

void HostStatus::detachLog() { logSink_->detach(); }

void HostStatus::closeWriters()
{
    std::lock_guard<std::mutex> lock(statusMutex_);
    logWriter_.reset();
    statusWriter_.reset();
}

void HostStatus::loop()
{
    // Statuses every second; the watchdog four times a second.
    std::unique_lock<std::mutex> lock(stopMutex_);
    auto nextStatus = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (!stopping_) {
        stopCv_.wait_for(lock, std::chrono::milliseconds(250));
        if (stopping_) break;
        lock.unlock();
        checkStalls();
        if (std::chrono::steady_clock::now() >= nextStatus) {
            nextStatus += std::chrono::seconds(1);
            ProcessSample now = sampleProcess();
            cpu_ = cpuPercent(lastSample_, now);
            lastSample_ = now;
            for (auto& r : runners_) publish(*r, true);
        }
        lock.lock();
    }
}

std::string HostStatus::stallOf(ComponentRunner& r, std::string* why) const
{
    const double deadline = r.config().deadline;
    const ComponentRunner::Busy busy = r.busy();
    if (deadline <= 0 || !busy.what || busy.seconds <= deadline) return toString(r.state());
    if (why) *why = fmt::format("stalled: its {} has been running for {:.1f} s, over its deadline of {:g} s", busy.what,
                                busy.seconds, deadline);
    return "stalled";
}

void HostStatus::checkStalls()
{
    for (auto& r : runners_) {
        std::string why;
        const bool now = stallOf(*r, &why) == "stalled";
        auto it = stalled_.find(r.get());
        if (now && it == stalled_.end()) {
            stalled_[r.get()] = r->busy().seconds;
            r->logger().error("{}", why);
            publish(*r, false);
        } else if (!now && it != stalled_.end()) {
            stalled_.erase(it);
            r->logger().warn("no longer stalled: the callback returned (state {})", toString(r->state()));
            publish(*r, false);
        }
    }
}

void HostStatus::publish(ComponentRunner& r, bool periodic)
{
    std::lock_guard<std::mutex> lock(statusMutex_);
    if (!statusWriter_) return;
    msg::ComponentStatus s;
    s.header().source(r.componentName());
    s.header().seq(++statusSeq_);
    s.header().stamp_ns(msg::nowNs());
    s.component_name(r.componentName());
    s.component_type(r.type().manifest.type);
    s.scenario(scenario_.name);
    s.process(process_);
    s.hostname(hostName());
    s.pid(static_cast<int32_t>(getpid()));
    std::string stallWhy;
    s.state(stallOf(r, &stallWhy));
    s.last_error(stallWhy.empty() ? r.lastError() : stallWhy);
    const Manifest& manifest = r.type().manifest;
    s.build_id(manifest.buildId.empty() ? manifest.library : manifest.buildId);
    s.previous_build_id(r.previousBuildId());
    s.swaps(r.swaps());
    for (const auto& [key, value] : r.properties()) {
        msg::KeyValue kv;
        kv.key(key);
        kv.value(formatValue(value));
        s.properties().push_back(kv);
    }
    for (const auto& [key, value] : r.metrics()) {
        msg::KeyValue kv;
        kv.key(key);
        kv.value(value);
        s.metrics().push_back(kv);
    }
    for (PortBase* p : r.ports()) {
        auto snap = p->stats().snapshot(periodic);
        msg::PortStatus ps;
        ps.name(p->name());
        ps.topic(p->topic());
        ps.type_name(p->type().name);
        ps.is_input(p->isInput());
        ps.required(p->required());
        ps.matched(p->matched());
        ps.count(snap.count);
        ps.rate_hz(snap.rateHz);
        ps.latency_ms(snap.latencyMs);
        ps.drops(snap.drops);
        ps.invalid(snap.invalid);
        ps.zero_copy_matched(p->zeroCopyMatched());
        ps.zero_copy(p->zeroCopyCount());
        addInvalidKinds(ps, snap.invalidKinds);
        s.ports().push_back(ps);
    }
    for (const ForeignPort& f : r.foreignPorts()) {
        msg::PortStatus ps;
        ps.name(f.name);
        ps.topic(f.topic);
        ps.type_name(f.type_name);
        ps.is_input(f.is_input);
        ps.matched(f.matched);
        ps.count(f.count);
        ps.invalid(f.invalid);
        addInvalidKinds(ps, f.invalid_kinds);
        s.ports().push_back(ps);
    }
    s.cpu_percent(cpu_);
    s.rss_bytes(lastSample_.rssBytes);
    statusWriter_->write(s);
}

}  // namespace smx::detail
