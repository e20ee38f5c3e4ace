// The control service of a host: see host_control.h.
#include "host_control.h"

#include <smx/plugin.h>

#include <fmt/format.h>

#include <chrono>
#include <future>
#include <thread>

namespace smx::detail {

HostControl::HostControl(dds::Participant& participant, std::string process, const Runners& runners)
    : process_(std::move(process)), runners_(runners),
      server_(
          participant, process_, [this](const msg::Control& c, msg::ControlReply& r) { return handle(c, r); },
          // A drain waits for acknowledgements, which arrive on the thread that delivers requests.
          [this](const msg::Control& c) { return c.target() == "host/" + process_ && c.command() == "drain"; })
{
}

bool HostControl::handle(const msg::Control& c, msg::ControlReply& reply)
{
    if (c.target() == "host/" + process_) {
        reply.target(c.target());
        reply.ok(false);
        if (c.command() == "drain")
            drain(c, reply);
        else
            reply.message("unknown command '" + c.command() + "' for a host (a host knows: drain)");
        return true;
    }
    ComponentRunner* runner = nullptr;
    for (auto& r : runners_) {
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

void HostControl::drain(const msg::Control& c, msg::ControlReply& reply)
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
        for (auto& r : runners_)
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
    for (auto& r : runners_) {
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

void HostControl::swap(ComponentRunner& runner, const msg::Control& c, msg::ControlReply& reply)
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
            reply.message("swap: type '" + typeName + "' is not loaded in process " + process_ +
                          "; give the plugin library that provides it (--library)");
            return;
        }
    }
    const ComponentRunner::SwapResult r = runner.swap(*type);
    reply.ok(r.ok);
    reply.message(r.message);
    addValue(reply, "start_ms", fmt::format("{:.3f}", r.startMs));
    addValue(reply, "old_build_id", r.oldBuildId);
    addValue(reply, "new_build_id", r.newBuildId);
}

}  // namespace smx::detail
