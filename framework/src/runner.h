// Runs one component instance: its thread, ports, lifecycle and error guard (private).
#pragma once

#include "port_impl.h"

#include <smx/component.h>
#include <smx/plugin.h>

#include <future>
#include <map>
#include <memory>
#include <mutex>

namespace smx::detail {

class ComponentRunner : public ComponentContext
{
  public:
    ComponentRunner(const ComponentConfig& config, const ComponentType& type, dds::Participant& participant,
                    std::shared_ptr<spdlog::logger> logger);
    // Called (on the component's thread) whenever the state or a match count changes. Set before start().
    void setChangedHook(std::function<void()> hook) { changed_ = std::move(hook); }
    ~ComponentRunner() override;

    void start();  // ports, instance, onInit, then connection check
    void stop();   // onExit, ports closed, thread joined

    State state() const { return state_.load(); }
    std::string lastError() const;
    const ComponentConfig& config() const { return config_; }
    // The type of the running instance (after a hot swap, the new one).
    const ComponentType& type() const { return *type_.load(); }
    Component* instance() const { return instance_.get(); }
    std::vector<PortBase*> ports() const;
    std::map<std::string, std::string> metrics() const;
    // The properties as they are now (a dynamic one may have been set while running).
    std::map<std::string, PropertyValue> properties() const;
    // Applies a validated value on the component's thread, between two messages; then the changed hook.
    // Applied on the component's thread between two messages; the future is ready once it is.
    std::future<void> setProperty(const std::string& name, PropertyValue value);

    // Hot swap, make-before-break: between two messages, on the component's thread, an instance of
    // `type` takes over the ports (their DDS readers and writers stay): the old instance's
    // saveState, the new one's onInit, restoreState and (when connected) onConnect; only when all
    // of them succeed the old instance gets onExit and is destroyed. Otherwise the new instance is
    // discarded and the old one goes on as before; `message` says why.
    struct SwapResult
    {
        bool ok = false;
        std::string message;
        double startMs = 0;  // the new instance's onInit + restoreState + onConnect
        std::string oldBuildId, newBuildId;
    };
    SwapResult swap(const ComponentType& type);
    std::string previousBuildId() const;
    uint32_t swaps() const { return swaps_.load(); }

    // For the watchdog: the input callback or timer running now and for how long; what is nullptr
    // when none runs.
    struct Busy
    {
        const char* what = nullptr;
        double seconds = 0;
    };
    Busy busy() const;
    // Waits up to `timeout` for the running callback to return; false if it is still running.
    bool waitIdle(std::chrono::milliseconds timeout) const;
    // For smx run's drain at the end of a scenario: what still waits to run here ("input 'cloud'",
    // "a callback", ...; empty when nothing does), and waiting until every output's reliable readers
    // have acknowledged what it wrote (false: not within `timeout`; `which` names the port).
    std::string pendingWork();
    bool waitAcknowledged(std::chrono::milliseconds timeout, std::string* which);

    // ComponentContext
    const std::string& componentName() const override { return config_.name; }
    PortImpl& port(const std::string& name, const msg::MessageType& type, bool input) override;
    const PropertyValue& propertyValue(const std::string& name) const override;
    TimerId every(std::chrono::nanoseconds period, std::function<void()> task) override;
    void cancel(TimerId id) override;
    spdlog::logger& logger() override { return *logger_; }
    void setMetric(const std::string& key, const std::string& value) override;
    void setForeignPort(const ForeignPort& port) override;
    std::vector<ForeignPort> foreignPorts() const;
    int domain() const override { return participant_.domain(); }

  private:
    void createPorts();
    std::string profileOf(const PortSpec& spec, const char* fallback) const;
    void updateConnection();
    bool allRequiredMatched() const;
    // Runs a hook or callback; an exception puts the component in `failed`.
    bool guard(const char* what, const std::function<void()>& fn);
    // guard() of an input callback or timer, timed for the watchdog.
    bool watched(const char* what, const std::function<void()>& fn);
    void setState(State s);
    void fail(const std::string& message);
    // The checks of swap(): ports the new type declares must be the running ones.
    std::string incompatibility(const ComponentType& type) const;
    // The current values carried over to `type`'s properties (defaults for new ones).
    std::map<std::string, PropertyValue> carriedProperties(const ComponentType& type, std::string& notes) const;

    const ComponentConfig& config_;
    std::atomic<const ComponentType*> type_;
    dds::Participant& participant_;
    std::shared_ptr<spdlog::logger> logger_;
    std::function<void()> changed_;
    std::atomic<State> state_{State::Created};
    mutable std::mutex mutex_;
    std::string lastError_;
    std::map<std::string, std::string> metrics_;
    std::map<std::string, ForeignPort> foreignPorts_;
    std::map<std::string, PropertyValue> properties_; // written on the component's thread only
    std::map<std::string, std::unique_ptr<InputPort>> inputs_;
    std::map<std::string, std::unique_ptr<OutputPort>> outputs_;
    std::unique_ptr<Component> instance_;
    std::vector<TimerId> timers_;  // the instance's timers (component thread only)
    std::string previousBuildId_;  // guarded by mutex_
    std::atomic<uint32_t> swaps_{0};
    std::atomic<int64_t> busySinceNs_{0};  // steady clock; 0: no callback running
    std::atomic<const char*> busyWhat_{nullptr};
    Executor executor_;
};

}  // namespace smx::detail
