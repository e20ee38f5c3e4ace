// smx host: runs one process group of a scenario until SIGINT or SIGTERM.
#include "common.h"

#include <smx/domain.h>
#include <smx/host.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

namespace smx::cli {

void addHost(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("host", "Run the components of one process group (started by `smx run`)");
    static std::string file, process;
    static std::vector<std::string> overrides, plugins;
    static std::optional<int> domain;
    cmd->add_option("--scenario", file, "scenario YAML file")->required();
    cmd->add_option("--process", process, "process group to run")->required();
    cmd->add_option("--set", overrides, "override a property: <component>.<property>=<value>");
    cmd->add_option("--plugin", plugins, "plugin library to load (default: every plugin on the path)");
    cmd->add_option("--domain", domain, "DDS domain id (default: $SMX_DOMAIN, then the scenario's)");
    cmd->callback([&status] {
        if (!checkZeroCopyEnvironment("smx host")) {
            status = kBadInput;
            return;
        }
        loadPluginsOrWarn(plugins);
        auto s = loadScenarioOrReport(file, overrides);
        if (!s) {
            status = kBadInput;
            return;
        }
        if (s->componentsIn(process).empty()) {
            std::cerr << "smx host: " << file << ": no process group '" << process << "'\n";
            status = kBadInput;
            return;
        }
        try {
            Host host(*s, process, dds::resolveDomain(domain, s->domain));
            host.start();
            waitForStopSignal();
            if (!host.stop()) {
                // A stalled callback cannot be interrupted: leave without waiting for it.
                for (const std::string& a : host.abandoned())
                    std::cerr << "smx host " << process << ": left behind at exit: " << a << "\n";
                std::cerr.flush();
                std::fflush(stdout);
                std::_Exit(kFailure);
            }
        } catch (const std::exception& e) {
            std::cerr << "smx host " << process << ": error: " << e.what() << "\n";
            status = kFailure;
        }
    });
}

}  // namespace smx::cli
