// ComponentStatus as JSON and in tree order: shared by `smx monitor --json` and `smx dashboard`.
#pragma once

#include <smx/status_watcher.h>

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <tuple>

namespace smx::cli {

// Seconds since the status was stamped.
double ageSeconds(const msg::ComponentStatus& s);

// Scenario, process, host, pid, component: the order of the tree.
using StatusKey = std::tuple<std::string, std::string, std::string, int32_t, std::string>;
std::map<StatusKey, const msg::ComponentStatus*> ordered(const StatusWatcher::Statuses& all);

// One component: identity, state (`shown_state` "disconnected" when the status is older than
// `staleS`, its host gone quiet), build, CPU, memory, properties, metrics and ports.
nlohmann::json statusJson(const msg::ComponentStatus& s, double staleS);

}  // namespace smx::cli
