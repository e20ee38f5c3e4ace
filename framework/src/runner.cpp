#include "runner.h"

namespace smx::detail {


ComponentRunner::ComponentRunner(const ComponentConfig& config, const ComponentType& type,
                                 dds::Participant& participant, std::shared_ptr<spdlog::logger> logger)
    : config_(config), type_(type), participant_(participant), logger_(std::move(logger)),
      properties_(config.properties), executor_(config.name)
{
}

ComponentRunner::~ComponentRunner() { stop(); }

void ComponentRunner::createPorts()
{
    for (const PortSpec& spec : type_.manifest.inputs) {
        InputPort::Hooks hooks;
        hooks.post = [this](std::function<void()> task) { executor_.post(std::move(task)); };
        hooks.onMatched = [this] { updateConnection(); };
        hooks.accepting = [this] { return state_ == State::Connected; };
        hooks.deliver = [this](const std::function<void()>& fn) { guard("input callback", fn); };
        inputs_[spec.name] = std::make_unique<InputPort>(
            participant_, spec.name, config_.inputs.at(spec.name), *spec.type, spec.required, std::move(hooks),
            spec.qosProfile.empty() ? dds::kReaderProfile : spec.qosProfile);
    }
    for (const PortSpec& spec : type_.manifest.outputs) {
        outputs_[spec.name] = std::make_unique<OutputPort>(
            participant_, spec.name, config_.outputs.at(spec.name), *spec.type, config_.name,
            spec.qosProfile.empty() ? dds::kWriterProfile : spec.qosProfile);
    }
}

void ComponentRunner::start()
{
    executor_.runSync([this] {
        if (!guard("creating ports", [this] { createPorts(); })) return;
        if (!guard("constructor", [this] { instance_ = type_.create(); })) return;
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
                               type_.manifest.type);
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

void ComponentRunner::setProperty(const std::string& name, PropertyValue value)
{
    executor_.post([this, name, value = std::move(value)] {
        std::string was;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            auto it = properties_.find(name);
            if (it == properties_.end()) return; // checked by the host against the manifest
            was = formatValue(it->second);
            it->second = value;
        }
        logger_->info("property {} = {} (was {})", name, formatValue(value), was);
        if (changed_) changed_();
    });
}

const PropertyValue& ComponentRunner::propertyValue(const std::string& name) const
{
    // Read on the component's thread, where setProperty writes: no lock needed for the value.
    auto it = properties_.find(name);
    if (it == properties_.end()) {
        throw std::logic_error("property '" + name + "' is not declared by " + type_.manifest.type);
    }
    return it->second;
}

TimerId ComponentRunner::every(std::chrono::nanoseconds period, std::function<void()> task)
{
    return executor_.every(period, [this, task = std::move(task)] {
        if (state_ == State::Connected) guard("timer", task);
    });
}

}  // namespace smx::detail
