// A host: the runners of its components, its control service (host_control.h) and its status and
// log publisher (host_status.h) on one participant.
#include <smx/host.h>

#include "host_control.h"
#include "host_status.h"
#include "runner.h"

#include <smx/dds.h>

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include <csignal>
#include <mutex>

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

struct Host::Impl
{
    Impl(const Scenario& s, std::string p, int domain)
        : scenario(s), process(std::move(p)),
          participant(domain, dds::kParticipantProfile, nullptr, dds::fdds::StatusMask::none(),
                      dds::kHostParticipantPrefix + process)
    {
    }

    const Scenario& scenario;
    std::string process;
    dds::Participant participant;
    std::unique_ptr<detail::HostStatus> status;
    std::vector<std::unique_ptr<detail::ComponentRunner>> runners;  // before control: its requests use them
    std::unique_ptr<detail::HostControl> control;
    std::mutex stopMutex;
    bool stopped = false;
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
    d.status = std::make_unique<detail::HostStatus>(d.participant, d.scenario, d.process, d.runners);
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
        auto logger = std::make_shared<spdlog::logger>(c->name, spdlog::sinks_init_list{console, d.status->logSink()});
        logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
        logger->set_level(spdlog::level::info);
        d.runners.push_back(std::make_unique<detail::ComponentRunner>(*c, *type, d.participant, logger));
    }
    // Status callbacks are set once every runner exists, so that none publishes half-built.
    for (auto& r : d.runners) {
        detail::ComponentRunner* raw = r.get();
        raw->setChangedHook([this, raw] { impl_->status->publish(*raw, false); });
    }
    for (auto& r : d.runners) r->start();
    d.control = std::make_unique<detail::HostControl>(d.participant, d.process, d.runners);
    d.status->startLoop();
}

bool Host::stop()
{
    Impl& d = *impl_;
    {
        std::lock_guard<std::mutex> lock(d.stopMutex);
        if (d.stopped) return d.abandoned.empty();
        d.stopped = true;
    }
    if (d.status) d.status->stopLoop();
    if (d.control) d.control->stop(); // waits for a request being handled
    d.control.reset();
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
    if (d.status) d.status->detachLog();
    if (!d.abandoned.empty()) return false;  // their ports still use the participant and the writers
    if (d.status) d.status->closeWriters();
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
