// The component base class. A component type is a plugin class with
//   static void describe(smx::ManifestBuilder&);   // description, ports, properties
// and the lifecycle hooks below; SMX_REGISTER_COMPONENT exports it (see plugin.h).
#pragma once

#include <smx/executor.h>
#include <smx/manifest.h>
#include <smx/params.h>
#include <smx/plugin.h>
#include <smx/ports.h>
#include <smx/property.h>

#include <spdlog/logger.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace smx {

// created → initialized → connected ⇄ disconnected → exited, plus failed.
enum class State { Created, Initialized, Connected, Disconnected, Exited, Failed };
const char* toString(State s);

// A topic a component reads or writes with DDS endpoints of its own, outside smx's ports (the ROS 2
// topics of Ros2Bridge): shown in ComponentStatus.ports beside the others, as the component counts it.
struct ForeignPort
{
    std::string name;       // as a port's name, e.g. "camera_points (ROS 2)"
    std::string topic;      // the DDS topic, e.g. "rt/camera/depth/color/points"
    std::string type_name;  // the DDS type name
    bool is_input = true;
    int matched = 0;
    uint64_t count = 0;                              // samples taken (inputs) or written (outputs)
    uint64_t invalid = 0;                            // inputs: samples refused
    std::map<std::string, uint64_t> invalid_kinds;  // those by the rule they broke
};

// What a component can ask of its host. Implemented by the host's runner.
class ComponentContext
{
  public:
    virtual ~ComponentContext() = default;
    virtual const std::string& componentName() const = 0;
    virtual PortImpl& port(const std::string& name, const msg::MessageType& type, bool input) = 0;
    virtual const PropertyValue& propertyValue(const std::string& name) const = 0;
    virtual TimerId every(std::chrono::nanoseconds period, std::function<void()> task) = 0;
    virtual void cancel(TimerId id) = 0;
    virtual spdlog::logger& logger() = 0;
    virtual void setMetric(const std::string& key, const std::string& value) = 0;
    // The DDS domain of the host (for components that open a DDS world of their own, as Ros2Bridge).
    virtual int domain() const = 0;
    virtual void setForeignPort(const ForeignPort& port) = 0;
};

class Component
{
  public:
    virtual ~Component() = default;

    // Read properties, get ports, set callbacks and timers. Inputs deliver only once connected.
    virtual void onInit() {}
    // Every required input has a matched writer.
    virtual void onConnect() {}
    // A required input lost its last writer.
    virtual void onDisconnect() {}
    // Shutdown.
    virtual void onExit() {}

    // Hot swap (smx swap): the running instance's state, handed to its replacement's
    // restoreState after the replacement's onInit and before its onConnect. A byte string, so that
    // it crosses between builds of a library; empty (the default): nothing is carried over.
    virtual std::string saveState() { return {}; }
    virtual void restoreState(const std::string& /*state*/) {}

    const std::string& name() const { return ctx().componentName(); }
    void attach(ComponentContext* ctx) { ctx_ = ctx; }

  protected:
    template <class T>
    Input<T> input(const std::string& port) { return Input<T>(ctx().port(port, msg::typeOf<T>(), true)); }
    template <class T>
    Output<T> output(const std::string& port) { return Output<T>(ctx().port(port, msg::typeOf<T>(), false)); }

    template <class T>
    T property(const std::string& name) const { return propertyAs<T>(ctx().propertyValue(name)); }
    // The properties `b` binds (params.h) applied to `p`: all of them (in onInit), or only the dynamic
    // ones (again before a message, as they may have been set since).
    template <class P>
    void applyProperties(const ParamBindings<P>& b, P& p) const
    {
        b.apply(p, [this](const std::string& n) -> const PropertyValue& { return ctx().propertyValue(n); });
    }
    template <class P>
    void applyDynamicProperties(const ParamBindings<P>& b, P& p) const
    {
        b.applyDynamic(p, [this](const std::string& n) -> const PropertyValue& { return ctx().propertyValue(n); });
    }

    // Runs `task` on the component's thread every `period_s` seconds while connected.
    TimerId every(double period_s, std::function<void()> task)
    {
        return ctx().every(std::chrono::nanoseconds(static_cast<int64_t>(period_s * 1e9)), std::move(task));
    }
    void cancel(TimerId id) { ctx().cancel(id); }

    spdlog::logger& log() const { return ctx().logger(); }
    // A component-defined counter shown in ComponentStatus.metrics.
    void setMetric(const std::string& key, const std::string& value) { ctx().setMetric(key, value); }
    // Says the component's work is done (a provider after its last file, the verifier after its last
    // push): metric `done` = `true`. A scenario's `end_when_done:` ends the run on it (smx run lets
    // the flow drain, stops the hosts, exits 0).
    void setDone() { ctx().setMetric("done", "true"); }
    // The latest counts of a topic the component reads or writes itself (by port.name), shown with
    // its ports in ComponentStatus (PortStatus; invalid and invalid_kinds as for smx's inputs).
    void reportForeignPort(const ForeignPort& port) { ctx().setForeignPort(port); }
    // The DDS domain the component's ports are on.
    int domain() const { return ctx().domain(); }

  private:
    ComponentContext& ctx() const
    {
        if (!ctx_) throw std::logic_error("component used before it was attached to a host");
        return *ctx_;
    }
    ComponentContext* ctx_ = nullptr;
};

}  // namespace smx
