#include "status_json.h"

namespace smx::cli {

double ageSeconds(const msg::ComponentStatus& s)
{
    return double(msg::nowNs() - s.header().stamp_ns()) * 1e-9;
}

std::map<StatusKey, const msg::ComponentStatus*> ordered(const StatusWatcher::Statuses& all)
{
    std::map<StatusKey, const msg::ComponentStatus*> out;
    for (const auto& [name, s] : all) out[{s.scenario(), s.process(), s.hostname(), s.pid(), name}] = &s;
    return out;
}

nlohmann::json statusJson(const msg::ComponentStatus& s, double staleS)
{
    nlohmann::json j;
    j["name"] = s.component_name();
    j["type"] = s.component_type();
    j["scenario"] = s.scenario();
    j["process"] = s.process();
    j["hostname"] = s.hostname();
    j["pid"] = s.pid();
    j["state"] = s.state();
    j["stale"] = ageSeconds(s) > staleS;
    j["shown_state"] = ageSeconds(s) > staleS && s.state() != "exited" ? "disconnected" : s.state();
    j["age_s"] = ageSeconds(s);
    j["build_id"] = s.build_id();
    j["previous_build_id"] = s.previous_build_id();
    j["swaps"] = s.swaps();
    j["last_error"] = s.last_error();
    j["cpu_percent"] = s.cpu_percent();
    j["rss_bytes"] = s.rss_bytes();
    j["properties"] = nlohmann::json::object();
    for (const auto& kv : s.properties()) j["properties"][kv.key()] = kv.value();
    j["metrics"] = nlohmann::json::object();
    for (const auto& kv : s.metrics()) j["metrics"][kv.key()] = kv.value();
    j["ports"] = nlohmann::json::array();
    for (const auto& p : s.ports()) {
        j["ports"].push_back({{"name", p.name()},
                              {"topic", p.topic()},
                              {"type", p.type_name()},
                              {"direction", p.is_input() ? "in" : "out"},
                              {"required", p.required()},
                              {"matched", p.matched()},
                              {"count", p.count()},
                              {"rate_hz", p.rate_hz()},
                              {"latency_ms", p.latency_ms()},
                              {"drops", p.drops()},
                              {"invalid", p.invalid()},
                              {"zero_copy_matched", p.zero_copy_matched()},
                              {"zero_copy", p.zero_copy()}});
    }
    return j;
}

}  // namespace smx::cli
