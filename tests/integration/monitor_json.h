// Reading `smx monitor --once --json` in the integration tests.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>

namespace smx::testing {

// `components` components, every one connected and every port of it above `minHz`.
inline bool allFlowing(const nlohmann::json& j, size_t components, double minHz)
{
    if (!j.is_object() || !j.contains("components") || j["components"].size() != components) return false;
    for (const auto& c : j["components"]) {
        if (c["state"] != "connected") return false;
        for (const auto& p : c["ports"])
            if (p["rate_hz"].get<double>() <= minHz) return false;
    }
    return true;
}

}  // namespace smx::testing
