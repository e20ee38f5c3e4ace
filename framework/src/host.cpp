#include <smx/host.h>

#include "runner.h"

#include <smx/control.h>
#include <smx/process_stats.h>

#include <smx/msg/types.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fmt/format.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <atomic>
#include <map>
#include <set>
#include <condition_variable>
#include <future>
#include <csignal>
#include <cstdlib>
#include <thread>
#include <unistd.h>

namespace smx {

const char* toString(State s)
{
    switch (s) {
    case State::Created: return "created";
    case State::Initialized: return "initialized";
    case State::Connected: return "connected";
    case State::Disconnected: return "disconnected";
    case State::Exited: return "exited";
    case State::Failed: return "failed";
    }
    return "?";
}

namespace {

std::string hostName()
{
    char buf[256] = {};
    gethostname(buf, sizeof(buf) - 1);
    return buf;
}

// Every log line of a host also goes out as a LogRecord on smx/monitor/log.
class DdsLogSink : public spdlog::sinks::base_sink<std::mutex>
{
  public:
    DdsLogSink(dds::fdds::DataWriter* writer, std::string process) : writer_(writer), process_(std::move(process)) {}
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
        writer_->write(&r);
    }
    void flush_() override {}

  private:
    dds::fdds::DataWriter* writer_;
    std::string process_;
    uint64_t seq_ = 0;
};

}  // namespace

struct Host::Impl
{
    Impl(const Scenario& s, std::string p, int domain)
        : scenario(s), process(std::move(p)),
          participant(domain, dds::kParticipantProfile, nullptr, dds::fdds::StatusMask::none(),
                      dds::kHostParticipantPrefix + process)
    {
    }

    void publishStatus(detail::ComponentRunner& r, bool periodic);
    void statusLoop();
    // The watchdog: a runner's callback past its deadline is `stalled`; reported when that begins
    // and ends. Returns the reported state and, when stalled, why.
    std::string stallOf(detail::ComponentRunner& r, std::string* why) const;
    void checkStalls();
    // A Control request for one of this host's components; false when none of them is its target.
    bool handle(const msg::Control& c, msg::ControlReply& reply);
    // "swap": args type and library (both optional); see smx swap.
    void swap(detail::ComponentRunner& runner, const msg::Control& c, msg::ControlReply& reply);
    // "drain" to "host/<process>": the end of a scenario (smx run, end_when_done). Answers once none
    // of this host's components has anything left to do (no callback running or queued, no sample
    // waiting in an input; seen twice, 50 ms apart) and every output's readers have acknowledged what
    // it wrote: what this host was sent is processed, what it wrote is with its readers. Arg timeout_s.
    void drain(const msg::Control& c, msg::ControlReply& reply);

    const Scenario& scenario;
    std::string process;
    dds::Participant participant;
    dds::fdds::DataWriter* statusWriter = nullptr;
    dds::fdds::DataWriter* logWriter = nullptr;
    std::unique_ptr<ControlServer> control;
    std::shared_ptr<DdsLogSink> logSink;
    std::vector<std::unique_ptr<detail::ComponentRunner>> runners;
    std::mutex statusMutex;
    uint64_t statusSeq = 0;
    ProcessSample lastSample = sampleProcess();
    double cpu = 0;
    std::thread statusThread;
    std::mutex stopMutex;
    std::condition_variable stopCv;
    bool stopping = false;
    bool stopped = false;
    std::map<detail::ComponentRunner*, double> stalled;  // runner -> seconds its callback had run when reported
    std::vector<std::string> abandoned;
};

Host::Host(const Scenario& scenario, std::string process, int domain)
    : impl_(std::make_unique<Impl>(scenario, std::move(process), domain))
{
}

Host::~Host()
{
    stop();
    // A stalled component's thread still runs its callback: it and what it uses are not destroyed.
    for (auto& r : impl_->runners) {
        if (r && r->busy().what) (void)r.release();
    }
}

std::vector<std::string> Host::abandoned() const { return impl_->abandoned; }

void Host::start()
{
    Impl& d = *impl_;
    // SMX_MONITORING=off: no status and no log records (smx_bench_monitor's baseline; `smx run` and
    // `smx monitor` then see nothing of this host).
    const char* monitoring = std::getenv("SMX_MONITORING");
    if (!(monitoring && std::string(monitoring) == "off")) {
        d.statusWriter = d.participant.createWriter(dds::kStatusTopic, msg::typeOf<msg::ComponentStatus>(),
                                                    dds::kStatusWriterProfile);
        d.logWriter = d.participant.createWriter(dds::kLogTopic, msg::typeOf<msg::LogRecord>(), dds::kWriterProfile);
    }
    d.logSink = std::make_shared<DdsLogSink>(d.logWriter, d.process);
    auto console = std::make_shared<spdlog::sinks::stdout_color_sink_mt>();
    // What killed processes left in /dev/shm (hundreds of MB after a few crashes of cloud writers).
    if (const dds::StaleSharedMemory stale = dds::removeStaleSharedMemory(); stale.files > 0) {
        spdlog::logger note("smx host", {console});
        note.set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
        note.info("removed {} files of shared memory ({:.1f} MB) that Fast DDS left "
                                                   "behind for processes that are gone",
                                                   stale.files, stale.bytes / 1e6);
    }
    for (const ComponentConfig* c : d.scenario.componentsIn(d.process)) {
        const ComponentType* type = Registry::instance().findType(c->type);
        if (!type) throw std::runtime_error("component type '" + c->type + "' is not loaded");
        auto logger = std::make_shared<spdlog::logger>(c->name, spdlog::sinks_init_list{console, d.logSink});
        logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
        logger->set_level(spdlog::level::info);
        d.runners.push_back(std::make_unique<detail::ComponentRunner>(*c, *type, d.participant, logger));
    }
    // Status callbacks are set once every runner exists, so that none publishes half-built.
    for (auto& r : d.runners) {
        detail::ComponentRunner* raw = r.get();
        raw->setChangedHook([this, raw] { impl_->publishStatus(*raw, false); });
    }
    for (auto& r : d.runners) r->start();
    // Requests for this host's components and for "host/<process>"; a drain on a thread of its own.
    d.control = std::make_unique<ControlServer>(
        d.participant, d.process, [this](const msg::Control& c, msg::ControlReply& r) { return impl_->handle(c, r); },
        [this](const msg::Control& c) { return c.target() == "host/" + impl_->process && c.command() == "drain"; });
    d.statusThread = std::thread([this] { impl_->statusLoop(); });
}

bool Host::stop()
{
    Impl& d = *impl_;
    {
        std::lock_guard<std::mutex> lock(d.stopMutex);
        if (d.stopped) return d.abandoned.empty();
        d.stopped = true;
        d.stopping = true;
    }
    d.stopCv.notify_all();
    if (d.control) d.control->stop(); // waits for a request being handled
    d.control.reset();
    if (d.statusThread.joinable()) d.statusThread.join();
    for (auto it = d.runners.rbegin(); it != d.runners.rend(); ++it) {
        detail::ComponentRunner& r = **it;
        const detail::ComponentRunner::Busy busy = r.busy();
        if (busy.what && !r.waitIdle(std::chrono::milliseconds(500))) {
            const std::string what = fmt::format("{} ({} running for {:.1f} s)", r.componentName(), busy.what,
                                                 r.busy().seconds);
            r.logger().error("cannot stop: its {} has been running for {:.1f} s; left behind", busy.what, r.busy().seconds);
            d.abandoned.push_back(what);
            continue;
        }
        r.stop();
    }
    if (d.logSink) d.logSink->detach();
    if (!d.abandoned.empty()) return false;  // their ports still use the participant and the writers
    d.participant.deleteWriter(d.logWriter);
    d.participant.deleteWriter(d.statusWriter);
    d.logWriter = d.statusWriter = nullptr;
    return true;
}

State Host::state(const std::string& component) const
{
    for (const auto& r : impl_->runners) {
        if (r->componentName() == component) return r->state();
    }
    throw std::out_of_range("no component '" + component + "' in this host");
}

Component* Host::instance(const std::string& component) const
{
    for (const auto& r : impl_->runners) {
        if (r->componentName() == component) return r->instance();
    }
    return nullptr;
}

bool Host::Impl::handle(const msg::Control& c, msg::ControlReply& reply)
{
    if (c.target() == "host/" + process) {
        reply.target(c.target());
        reply.ok(false);
        if (c.command() == "drain")
            drain(c, reply);
        else
            reply.message("unknown command '" + c.command() + "' for a host (a host knows: drain)");
        return true;
    }
    detail::ComponentRunner* runner = nullptr;
    for (auto& r : runners) {
        if (r->componentName() == c.target()) runner = r.get();
    }
    if (!runner) return false;
    reply.target(c.target());
    reply.ok(false);
    if (c.command() == "swap") {
        swap(*runner, c, reply);
        return true;
    }
    if (c.command() != "set") {
        reply.message("unknown command '" + c.command() + "' (this host knows: set, swap)");
        return true;
    }
    const Manifest& m = runner->type().manifest;
    if (c.args().empty()) {
        reply.message("nothing to set: give <property>=<value>");
        return true;
    }
    // Every value is checked before any is applied: all or nothing.
    std::vector<std::pair<std::string, PropertyValue>> values;
    for (const msg::KeyValue& kv : c.args()) {
        const PropertySpec* spec = m.findProperty(kv.key());
        if (!spec) {
            std::string known;
            for (const PropertySpec& p : m.properties) known += (known.empty() ? "" : ", ") + p.name;
            reply.message(c.target() + " (" + m.type + ") has no property '" + kv.key() + "' (it has: " + known + ")");
            return true;
        }
        if (!spec->dynamic) {
            std::string dynamic;
            for (const PropertySpec& p : m.properties)
                if (p.dynamic) dynamic += (dynamic.empty() ? "" : ", ") + p.name;
            reply.message("property '" + kv.key() + "' of " + c.target() + " (" + m.type +
                          ") is not dynamic: change it in the scenario and restart (dynamic: " +
                          (dynamic.empty() ? "none" : dynamic) + ")");
            return true;
        }
        try {
            values.emplace_back(kv.key(), parseValue(*spec, kv.value()));
        } catch (const PropertyError& e) {
            reply.message(c.target() + "." + kv.key() + "=" + kv.value() + ": " + e.what());
            return true;
        }
    }
    std::string done;
    std::future<void> applied;
    for (auto& [name, value] : values) {
        done += (done.empty() ? "" : ", ") + name + " = " + formatValue(value);
        applied = runner->setProperty(name, std::move(value));
    }
    reply.ok(true);
    // The reply comes once the change is in: what the component publishes after it was computed with
    // the new values. A callback that runs on (a stalled component) is not waited for.
    if (applied.wait_for(std::chrono::seconds(2)) == std::future_status::ready)
        reply.message(done + " (applied between two messages)");
    else
        reply.message(done + " (queued: the component's callback has been running for over 2 s; applied when it returns)");
    return true;
}

namespace {

void addValue(msg::ControlReply& reply, const std::string& key, const std::string& value)
{
    msg::KeyValue kv;
    kv.key(key);
    kv.value(value);
    reply.values().push_back(kv);
}

}  // namespace

void Host::Impl::drain(const msg::Control& c, msg::ControlReply& reply)
{
    double timeoutS = 10;
    for (const msg::KeyValue& kv : c.args()) {
        if (kv.key() != "timeout_s") {
            reply.message("drain: unknown argument '" + kv.key() + "' (known: timeout_s)");
            return;
        }
        try {
            timeoutS = std::stod(kv.value());
        } catch (const std::exception&) {
            reply.message("drain: timeout_s: expected seconds, got '" + kv.value() + "'");
            return;
        }
    }
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    const auto until = t0 + std::chrono::milliseconds(static_cast<int64_t>(timeoutS * 1000));
    auto pending = [this]() -> std::string {
        for (auto& r : runners)
            if (std::string what = r->pendingWork(); !what.empty()) return r->componentName() + ": " + what;
        return {};
    };
    std::string what;
    for (int quiet = 0; quiet < 2;) {
        what = pending();
        quiet = what.empty() ? quiet + 1 : 0;
        if (quiet < 2 && Clock::now() >= until) {
            reply.message(fmt::format("not drained in {:.1f} s: {} still had work", timeoutS, what));
            return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(what.empty() ? 50 : 10));
    }
    for (auto& r : runners) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
        std::string port;
        if (!r->waitAcknowledged(std::max(left, std::chrono::milliseconds(1)), &port)) {
            reply.message(fmt::format("not drained in {:.1f} s: {}'s {} not acknowledged by all its readers",
                                      timeoutS, r->componentName(), port));
            return;
        }
    }
    reply.ok(true);
    reply.message(fmt::format("drained in {:.2f} s", std::chrono::duration<double>(Clock::now() - t0).count()));
}

void Host::Impl::swap(detail::ComponentRunner& runner, const msg::Control& c, msg::ControlReply& reply)
{
    std::string typeName, library;
    for (const msg::KeyValue& kv : c.args()) {
        if (kv.key() == "type") {
            typeName = kv.value();
        } else if (kv.key() == "library") {
            library = kv.value();
        } else {
            reply.message("swap: unknown argument '" + kv.key() + "' (known: type, library)");
            return;
        }
    }
    const ComponentType& current = runner.type();
    if (typeName.empty()) typeName = current.manifest.type;
    // Without a library: a fresh copy of the file the type came from (rebuilt code is picked up),
    // unless another type that this host already has is asked for.
    if (library.empty() && typeName == current.manifest.type) library = current.manifest.library;
    const ComponentType* type = nullptr;
    if (!library.empty()) {
        std::vector<const ComponentType*> loaded;
        try {
            loaded = loadPluginCopy(library);
        } catch (const std::exception& e) {
            reply.message(std::string("swap: ") + e.what());
            return;
        }
        std::string names;
        for (const ComponentType* t : loaded) {
            if (t->manifest.type == typeName) type = t;
            names += (names.empty() ? "" : ", ") + t->manifest.type;
        }
        if (!type) {
            reply.message("swap: " + library + " registers no type '" + typeName + "' (it registers: " + names + ")");
            return;
        }
    } else {
        type = Registry::instance().findType(typeName);
        if (!type) {
            reply.message("swap: type '" + typeName + "' is not loaded in process " + process +
                          "; give the plugin library that provides it (--library)");
            return;
        }
    }
    const detail::ComponentRunner::SwapResult r = runner.swap(*type);
    reply.ok(r.ok);
    reply.message(r.message);
    addValue(reply, "start_ms", fmt::format("{:.3f}", r.startMs));
    addValue(reply, "old_build_id", r.oldBuildId);
    addValue(reply, "new_build_id", r.newBuildId);
}

void Host::Impl::statusLoop()
{
    // Statuses every second; the watchdog four times a second.
    std::unique_lock<std::mutex> lock(stopMutex);
    auto nextStatus = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    while (!stopping) {
        stopCv.wait_for(lock, std::chrono::milliseconds(250));
        if (stopping) break;
        lock.unlock();
        checkStalls();
        if (std::chrono::steady_clock::now() >= nextStatus) {
            nextStatus += std::chrono::seconds(1);
            ProcessSample now = sampleProcess();
            cpu = cpuPercent(lastSample, now);
            lastSample = now;
            for (auto& r : runners) publishStatus(*r, true);
        }
        lock.lock();
    }
}

std::string Host::Impl::stallOf(detail::ComponentRunner& r, std::string* why) const
{
    const double deadline = r.config().deadline;
    const detail::ComponentRunner::Busy busy = r.busy();
    if (deadline <= 0 || !busy.what || busy.seconds <= deadline) return toString(r.state());
    if (why) *why = fmt::format("stalled: its {} has been running for {:.1f} s, over its deadline of {:g} s", busy.what,
                                busy.seconds, deadline);
    return "stalled";
}

void Host::Impl::checkStalls()
{
    for (auto& r : runners) {
        std::string why;
        const bool now = stallOf(*r, &why) == "stalled";
        auto it = stalled.find(r.get());
        if (now && it == stalled.end()) {
            stalled[r.get()] = r->busy().seconds;
            r->logger().error("{}", why);
            publishStatus(*r, false);
        } else if (!now && it != stalled.end()) {
            stalled.erase(it);
            r->logger().warn("no longer stalled: the callback returned (state {})", toString(r->state()));
            publishStatus(*r, false);
        }
    }
}

void Host::Impl::publishStatus(detail::ComponentRunner& r, bool periodic)
{
    std::lock_guard<std::mutex> lock(statusMutex);
    if (!statusWriter) return;
    msg::ComponentStatus s;
    s.header().source(r.componentName());
    s.header().seq(++statusSeq);
    s.header().stamp_ns(msg::nowNs());
    s.component_name(r.componentName());
    s.component_type(r.type().manifest.type);
    s.scenario(scenario.name);
    s.process(process);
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
    for (detail::PortBase* p : r.ports()) {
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
        for (const auto& [kind, n] : snap.invalidKinds) {
            msg::KeyValue kv;
            kv.key(kind);
            kv.value(std::to_string(n));
            ps.invalid_kinds().push_back(kv);
        }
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
        for (const auto& [kind, n] : f.invalid_kinds) {
            msg::KeyValue kv;
            kv.key(kind);
            kv.value(std::to_string(n));
            ps.invalid_kinds().push_back(kv);
        }
        s.ports().push_back(ps);
    }
    s.cpu_percent(cpu);
    s.rss_bytes(lastSample.rssBytes);
    statusWriter->write(&s);
}

void blockStopSignals()
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

int waitForStopSignal()
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    int sig = 0;
    sigwait(&set, &sig);
    return sig;
}

}  // namespace smx
