#include "common.h"

#include <iostream>
#include <set>

namespace smx::cli {

void loadPluginsOrWarn(const std::vector<std::string>& only)
{
    std::vector<std::string> errors;
    if (only.empty()) {
        errors = loadPlugins();
    } else {
        // Each library's own directory, so that only the named files are opened.
        for (const std::string& lib : only) {
            auto slash = lib.rfind('/');
            std::string dir = slash == std::string::npos ? "." : lib.substr(0, slash);
            for (const std::string& e : loadPlugins({dir})) errors.push_back(e);
        }
    }
    for (const std::string& e : errors) std::cerr << "smx: warning: cannot load plugin " << e << "\n";
}

std::optional<Scenario> loadScenarioOrReport(const std::string& file, const std::vector<std::string>& overrides)
{
    try {
        return loadScenario(file, Registry::instance(), overrides);
    } catch (const ConfigError& e) {
        std::cerr << e.what() << "\n";
        return std::nullopt;
    }
}

std::vector<std::string> librariesOf(const Scenario& s)
{
    std::set<std::string> libs;
    for (const ComponentConfig& c : s.components) {
        if (const Manifest* m = Registry::instance().find(c.type); m && !m->library.empty()) libs.insert(m->library);
    }
    return {libs.begin(), libs.end()};
}

}  // namespace smx::cli
