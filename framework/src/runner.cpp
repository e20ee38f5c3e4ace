#include "runner.h"

#include <Common.h>

#include <fmt/format.h>

#include <algorithm>
#include <thread>

namespace smx::detail {


ComponentRunner::ComponentRunner(const ComponentConfig& config, const ComponentType& type,
                                 dds::Participant& participant, std::shared_ptr<spdlog::logger> logger)
    : config_(config), type_(&type), participant_(participant), logger_(std::move(logger)),
      properties_(config.properties), executor_(config.name)
{
}

ComponentRunner::~ComponentRunner() { stop(); }

std::string ComponentRunner::profileOf(const PortSpec& spec, const char* fallback) const
{
    // The scenario's `qos:` first, then the port's declared profile, then smx's default.
    if (auto it = config_.qos.find(spec.name); it != config_.qos.end()) return it->second;
    return spec.qosProfile.empty() ? fallback : spec.qosProfile;
}

void ComponentRunner::createPorts()
{
    for (const PortSpec& spec : type().manifest.inputs) {
        InputPort::Hooks hooks;
        hooks.post = [this](std::function<void()> task) { executor_.post(std::move(task)); };
        hooks.onMatched = [this] { updateConnection(); };
        hooks.accepting = [this] { return state_ == State::Connected; };
        hooks.deliver = [this](const std::function<void()>& fn) { watched("input callback", fn); };
        hooks.firstInvalid = [this](const InputPort& port, const msg::Header& h, const msg::Problem& p) {
            logger_->warn("input '{}' ({}, {}): dropped an invalid sample from '{}' #{}: {}: {} (further samples "
                          "with this problem are counted in the port's status, not logged)",
                          port.name(), port.topic(), port.type().name, h.source().substr(0, 64), h.seq(), p.kind,
                          p.detail);
        };
        hooks.firstOverwritten = [this](const InputPort& port, const msg::Header& h) {
            logger_->warn("input '{}' ({}): the sample from '{}' #{} was overwritten by its writer while the onView "
                          "callback read it (the writer keeps {} samples; a slower callback should use onMessage, "
                          "which copies); counted as invalid kind 'overwritten while read', not logged again",
                          port.name(), port.topic(), h.source().substr(0, 64), h.seq(), kPlainDepth);
        };
        inputs_[spec.name] = std::make_unique<InputPort>(
            participant_, spec.name, config_.inputs.at(spec.name), *spec.type, spec.required, std::move(hooks),
            profileOf(spec, dds::kReaderProfile));
    }
    for (const PortSpec& spec : type().manifest.outputs) {
        outputs_[spec.name] = std::make_unique<OutputPort>(
            participant_, spec.name, config_.outputs.at(spec.name), *spec.type, config_.name,
            profileOf(spec, dds::kWriterProfile));
    }
    for (const auto& [name, port] : inputs_)
        if (!port->zeroCopyProblem().empty())
            logger_->warn("input '{}' ({}): no zero-copy path, serialized only: {}", name, port->topic(),
                          port->zeroCopyProblem());
    for (const auto& [name, port] : outputs_)
        if (!port->zeroCopyProblem().empty())
            logger_->warn("output '{}' ({}): no zero-copy path, serialized only: {}", name, port->topic(),
                          port->zeroCopyProblem());
}

void ComponentRunner::start()
{
    executor_.runSync([this] {
        if (!guard("creating ports", [this] { createPorts(); })) return;
        if (!guard("constructor", [this] { instance_ = type().create(); })) return;
        instance_->attach(this);
        if (!guard("onInit", [this] { instance_->onInit(); })) return;
        setState(State::Initialized);
        updateConnection();
    });
}

void ComponentRunner::stop()
{
    executor_.runSync([this] {
        State s = state_;
        if (s == State::Exited) return;
        if (instance_ && s != State::Created) guard("onExit", [this] { instance_->onExit(); });
        for (auto& [name, port] : inputs_) port->close();
        for (auto& [name, port] : outputs_) port->close();
        if (state_ != State::Failed) setState(State::Exited);
    });
    executor_.stop();
}

bool ComponentRunner::allRequiredMatched() const
{
    for (const auto& [name, port] : inputs_) {
        if (port->required() && port->matched() == 0) return false;
    }
    return true;
}

void ComponentRunner::updateConnection()
{
    State s = state_;
    bool ready = allRequiredMatched();
    if ((s == State::Initialized || s == State::Disconnected) && ready) {
        setState(State::Connected);
        if (!guard("onConnect", [this] { instance_->onConnect(); })) return;
        for (auto& [name, port] : inputs_) port->drain();  // what arrived before onConnect
    } else if (s == State::Connected && !ready) {
        setState(State::Disconnected);
        guard("onDisconnect", [this] { instance_->onDisconnect(); });
    } else if (s != State::Created && s != State::Failed && s != State::Exited) {
        if (changed_) changed_();  // matched counts changed
    }
}

bool ComponentRunner::guard(const char* what, const std::function<void()>& fn)
{
    try {
        fn();
        return true;
    } catch (const std::exception& e) {
        fail(std::string(what) + ": " + e.what());
    } catch (...) {
        fail(std::string(what) + ": unknown exception");
    }
    return false;
}

namespace {
int64_t steadyNs()
{
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

bool ComponentRunner::watched(const char* what, const std::function<void()>& fn)
{
    busyWhat_ = what;
    busySinceNs_ = steadyNs();
    const bool ok = guard(what, fn);
    busySinceNs_ = 0;
    return ok;
}

ComponentRunner::Busy ComponentRunner::busy() const
{
    const int64_t since = busySinceNs_.load();
    if (since == 0) return {};
    return Busy{busyWhat_.load(), (steadyNs() - since) * 1e-9};
}

bool ComponentRunner::waitIdle(std::chrono::milliseconds timeout) const
{
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (busySinceNs_.load() != 0) {
        if (std::chrono::steady_clock::now() >= end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return true;
}

void ComponentRunner::fail(const std::string& message)
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        lastError_ = message;
    }
    logger_->error("failed in {}", message);
    setState(State::Failed);
}

void ComponentRunner::setState(State s)
{
    State old = state_.exchange(s);
    if (old == s) return;
    logger_->debug("{} -> {}", toString(old), toString(s));
    if (changed_) changed_();
}

std::string ComponentRunner::lastError() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return lastError_;
}

std::string ComponentRunner::pendingWork()
{
    if (busySinceNs_.load() != 0 || !executor_.idle()) return "a callback or timer";
    for (const auto& [name, port] : inputs_)
        if (!port->idle()) return "input '" + name + "'";
    return {};
}

bool ComponentRunner::waitAcknowledged(std::chrono::milliseconds timeout, std::string* which)
{
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (const auto& [name, port] : outputs_) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
        if (left.count() <= 0 || !port->waitAcknowledged(left)) {
            if (which) *which = "output '" + name + "' (" + port->topic() + ")";
            return false;
        }
    }
    return true;
}

std::vector<PortBase*> ComponentRunner::ports() const
{
    std::vector<PortBase*> out;
    for (const auto& [name, port] : inputs_) out.push_back(port.get());
    for (const auto& [name, port] : outputs_) out.push_back(port.get());
    return out;
}

std::map<std::string, std::string> ComponentRunner::metrics() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return metrics_;
}

void ComponentRunner::setMetric(const std::string& key, const std::string& value)
{
    std::lock_guard<std::mutex> lock(mutex_);
    metrics_[key] = value;
}

void ComponentRunner::setForeignPort(const ForeignPort& port)
{
    std::lock_guard<std::mutex> lock(mutex_);
    foreignPorts_[port.name] = port;
}

std::vector<ForeignPort> ComponentRunner::foreignPorts() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ForeignPort> out;
    for (const auto& [name, port] : foreignPorts_) out.push_back(port);
    return out;
}

PortImpl& ComponentRunner::port(const std::string& name, const msg::MessageType& type, bool input)
{
    PortBase* p = nullptr;
    if (input) {
        auto it = inputs_.find(name);
        if (it != inputs_.end()) p = it->second.get();
    } else {
        auto it = outputs_.find(name);
        if (it != outputs_.end()) p = it->second.get();
    }
    if (!p) {
        throw std::logic_error(std::string(input ? "input" : "output") + " port '" + name + "' is not declared by " +
                               this->type().manifest.type);
    }
    if (&p->type() != &type) {
        throw std::logic_error("port '" + name + "' carries " + p->type().name + ", not " + type.name);
    }
    return *p;
}

std::map<std::string, PropertyValue> ComponentRunner::properties() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return properties_;
}

std::future<void> ComponentRunner::setProperty(const std::string& name, PropertyValue value)
{
    auto applied = std::make_shared<std::promise<void>>();
    std::future<void> done = applied->get_future();
    executor_.post([this, name, value = std::move(value), applied] {
        std::string was;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = properties_.find(name);
            if (it == properties_.end()) {  // checked by the host against the manifest
                applied->set_value();
                return;
            }
            was = formatValue(it->second);
            it->second = value;
        }
        logger_->info("property {} = {} (was {})", name, formatValue(value), was);
        applied->set_value();
        if (changed_) changed_();
    });
    return done;
}

const PropertyValue& ComponentRunner::propertyValue(const std::string& name) const
{
    // Read on the component's thread, where setProperty writes: no lock needed for the value.
    auto it = properties_.find(name);
    if (it == properties_.end()) {
        throw std::logic_error("property '" + name + "' is not declared by " + type().manifest.type);
    }
    return it->second;
}

TimerId ComponentRunner::every(std::chrono::nanoseconds period, std::function<void()> task)
{
    const TimerId id = executor_.every(period, [this, task = std::move(task)] {
        if (state_ == State::Connected) watched("timer", task);
    });
    timers_.push_back(id);
    return id;
}

void ComponentRunner::cancel(TimerId id)
{
    executor_.cancel(id);
    timers_.erase(std::remove(timers_.begin(), timers_.end(), id), timers_.end());
}

std::string ComponentRunner::previousBuildId() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return previousBuildId_;
}

namespace {

std::string buildIdOf(const ComponentType& t) { return t.manifest.buildId.empty() ? t.manifest.library : t.manifest.buildId; }

// Runs a hook of an instance that is not (yet) the running one: its exception is returned, and
// does not fail the component.
std::string attempt(const std::function<void()>& fn)
{
    try {
        fn();
        return {};
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "unknown exception";
    }
}

}  // namespace

std::string ComponentRunner::incompatibility(const ComponentType& t) const
{
    const Manifest& m = t.manifest;
    // Every port the new type declares must be one the running instance has, of the same message type.
    const auto check = [&](const std::vector<PortSpec>& specs, const auto& ports, const char* kind) -> std::string {
        for (const PortSpec& spec : specs) {
            auto it = ports.find(spec.name);
            if (it == ports.end()) {
                return fmt::format("{} declares {} '{}', which the running {} has not (the scenario wires no topic to it)",
                                   m.type, kind, spec.name, type().manifest.type);
            }
            if (&it->second->type() != spec.type) {
                return fmt::format("{} {} '{}' carries {}, the running port {}", m.type, kind, spec.name, spec.type->name,
                                   it->second->type().name);
            }
        }
        return {};
    };
    std::string why = check(m.inputs, inputs_, "input");
    return why.empty() ? check(m.outputs, outputs_, "output") : why;
}

std::map<std::string, PropertyValue> ComponentRunner::carriedProperties(const ComponentType& t, std::string& notes) const
{
    std::map<std::string, PropertyValue> out;
    for (const PropertySpec& spec : t.manifest.properties) {
        auto it = properties_.find(spec.name);
        if (it != properties_.end()) {
            try {
                out[spec.name] = parseValue(spec, formatValue(it->second)); // validated against the new spec
                continue;
            } catch (const PropertyError& e) {
                notes += fmt::format("; {} = {} does not fit the new type ({}), ", spec.name, formatValue(it->second), e.what());
            }
        }
        if (!spec.defaultValue) {
            throw PropertyError(fmt::format("the new {} requires property '{}', which the running one has not",
                                            t.manifest.type, spec.name));
        }
        out[spec.name] = *spec.defaultValue;
        if (it != properties_.end()) notes += "default " + formatValue(*spec.defaultValue) + " used";
    }
    return out;
}

ComponentRunner::SwapResult ComponentRunner::swap(const ComponentType& newType)
{
    SwapResult result;
    executor_.runSync([&] {
        const ComponentType& oldType = type();
        result.oldBuildId = buildIdOf(oldType);
        result.newBuildId = buildIdOf(newType);
        const State was = state_;
        if (!instance_ || was == State::Created || was == State::Exited) {
            result.message = fmt::format("{} is {}: nothing to swap", config_.name, toString(was));
            return;
        }
        if (std::string why = incompatibility(newType); !why.empty()) {
            result.message = why;
            return;
        }
        std::string notes;
        std::map<std::string, PropertyValue> newProperties;
        try {
            newProperties = carriedProperties(newType, notes);
        } catch (const PropertyError& e) {
            result.message = e.what();
            return;
        }
        std::string state;
        if (was != State::Failed) {
            if (std::string e = attempt([&] { state = instance_->saveState(); }); !e.empty()) {
                result.message = "the running instance's saveState threw: " + e;
                return;
            }
        }
        // What the old instance set up, to restore if the new one fails.
        std::map<std::string, InputPort::Callbacks> oldCallbacks;
        for (auto& [name, port] : inputs_) {
            oldCallbacks[name] = port->callbacks();
            port->setCallback(nullptr); // an input the new instance does not use delivers to nobody
        }
        std::vector<TimerId> oldTimers = std::move(timers_);
        timers_.clear();
        std::map<std::string, PropertyValue> oldProperties;
        std::map<std::string, std::string> oldMetrics;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            oldMetrics = metrics_;
            oldProperties = std::move(properties_);
            properties_ = std::move(newProperties);
        }
        type_ = &newType;

        const auto t0 = std::chrono::steady_clock::now();
        std::unique_ptr<Component> fresh;
        std::string stage = "constructor";
        std::string error = attempt([&] { fresh = newType.create(); });
        if (error.empty()) {
            fresh->attach(this);
            stage = "onInit";
            error = attempt([&] { fresh->onInit(); });
        }
        if (error.empty() && !state.empty()) {
            stage = "restoreState";
            error = attempt([&] { fresh->restoreState(state); });
        }
        if (error.empty() && was == State::Connected) {
            stage = "onConnect";
            error = attempt([&] { fresh->onConnect(); });
        }
        result.startMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

        if (!error.empty()) {
            // Break nothing: the old instance's callbacks, timers, properties and type come back.
            for (TimerId id : timers_) executor_.cancel(id);
            timers_ = std::move(oldTimers);
            for (auto& [name, port] : inputs_) port->setCallbacks(oldCallbacks[name]);
            {
                std::lock_guard<std::mutex> lock(mutex_);
                properties_ = std::move(oldProperties);
                metrics_ = std::move(oldMetrics);
            }
            type_ = &oldType;
            if (fresh) attempt([&] { fresh.reset(); });
            result.message = fmt::format("the new {} ({}) failed in {}: {}; the running instance ({}) goes on",
                                         newType.manifest.type, result.newBuildId, stage, error, result.oldBuildId);
            logger_->error("swap refused: {}", result.message);
            return;
        }
        // The new instance runs; the old one is told to exit and destroyed. Its library stays loaded.
        for (TimerId id : oldTimers) executor_.cancel(id);
        if (was != State::Failed) {
            if (std::string e = attempt([&] { instance_->onExit(); }); !e.empty()) {
                logger_->warn("the replaced instance's onExit threw: {}", e);
            }
        }
        attempt([&] { instance_.reset(); });
        instance_ = std::move(fresh);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            previousBuildId_ = result.oldBuildId;
            if (was == State::Failed) lastError_.clear();
        }
        ++swaps_;
        result.ok = true;
        result.message = fmt::format("{} -> {} ({}), new instance started in {:.1f} ms{}", result.oldBuildId,
                                     result.newBuildId, newType.manifest.type, result.startMs, notes);
        logger_->info("swapped: {}", result.message);
        if (was == State::Failed) {
            setState(State::Initialized);
            updateConnection();
        } else if (changed_) {
            changed_();
        }
    });
    return result;
}

}  // namespace smx::detail
