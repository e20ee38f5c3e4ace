#include "common.h"

#include <smx/domain.h>

#include <csignal>
#include <cstdlib>

#include <iostream>
#include <set>

namespace smx::cli {

bool stopSignalWithin(double seconds)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    const auto ns = static_cast<long long>(seconds * 1e9);
    timespec ts{static_cast<time_t>(ns / 1000000000), static_cast<long>(ns % 1000000000)};
    const int sig = sigtimedwait(&set, nullptr, &ts);
    return sig == SIGINT || sig == SIGTERM;
}


void loadPluginsOrWarn(const std::vector<std::string>& only)
{
    for (const std::string& e : only.empty() ? loadPlugins() : loadPluginFiles(only)) {
        std::cerr << "smx: warning: cannot load plugin " << e << "\n";
    }
}

void addDiscoveryServerOption(CLI::App* cmd, std::string& list)
{
    cmd->add_option("--discovery-server", list,
                    "discover through Fast DDS discovery servers instead of multicast: 'ip[:port];...', the n-th "
                    "the one started with `fast-discovery-server -i n` (port default 11811); default "
                    "$SMX_DISCOVERY_SERVER");
}

bool applyDiscoveryServer(const std::string& command, const std::string& list)
{
    if (!list.empty()) setenv("SMX_DISCOVERY_SERVER", list.c_str(), 1);
    const std::string servers = dds::discoveryServerFromEnvironment();
    if (servers.empty()) return true;
    try {
        dds::checkDiscoveryServers(servers);
    } catch (const std::exception& e) {
        // Fast DDS logs its own line from its log thread: let it out first, then ours in one write.
        dds::flushDdsLog();
        std::cerr << (command + ": --discovery-server: " + e.what() + "\n") << std::flush;
        return false;
    }
    return true;
}

bool checkZeroCopyEnvironment(const std::string& command)
{
    try {
        dds::zeroCopyFromEnvironment();
        return true;
    } catch (const std::exception& e) {
        std::cerr << command << ": " << e.what() << "\n";
        return false;
    }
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
