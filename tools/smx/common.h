// Shared pieces of the `smx` command's subcommands.
#pragma once

#include <smx/plugin.h>
#include <smx/scenario.h>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace smx::cli {

// Exit statuses.
inline constexpr int kOk = 0;
inline constexpr int kFailure = 1;
inline constexpr int kBadInput = 2;  // bad scenario, bad arguments

// Loads the plugins (`only` empty: every plugin on the path), printing load failures to stderr.
void loadPluginsOrWarn(const std::vector<std::string>& only = {});
// False (after saying why on stderr as "<command>: SMX_ZERO_COPY=...") when $SMX_ZERO_COPY has a value
// dds::zeroCopyFromEnvironment cannot read.
bool checkZeroCopyEnvironment(const std::string& command);
// `--discovery-server LIST` of smx run and smx agent: an option that, when given, sets
// $SMX_DISCOVERY_SERVER for this process and the hosts it starts (smx/domain.h).
void addDiscoveryServerOption(CLI::App* cmd, std::string& list);
// Sets $SMX_DISCOVERY_SERVER from `list` (when not empty) and checks it; false, with the error printed
// as "<command>: --discovery-server: ...", when it cannot be read.
bool applyDiscoveryServer(const std::string& command, const std::string& list);

// Loads and validates a scenario; prints the one-line error and returns nullopt on failure.
std::optional<Scenario> loadScenarioOrReport(const std::string& file, const std::vector<std::string>& overrides);

// The plugin libraries that provide the scenario's component types.
std::vector<std::string> librariesOf(const Scenario& s);

void addRun(CLI::App& app, int& status);
void addDashboard(CLI::App& app, int& status);
void addHost(CLI::App& app, int& status);
void addValidate(CLI::App& app, int& status);
void addComponent(CLI::App& app, int& status);
void addTopic(CLI::App& app, int& status);
void addEval(CLI::App& app, int& status);
// Waits up to `seconds` for SIGINT or SIGTERM (blocked by main() for sigwait); true when one came.
bool stopSignalWithin(double seconds);
void addMonitor(CLI::App& app, int& status);
void addView(CLI::App& app, int& status);
void addRecord(CLI::App& app, int& status);
void addReplay(CLI::App& app, int& status);
void addTest(CLI::App& app, int& status);  // execs smx_test
// The program `name` next to this executable (smx_view, smx_eval, ...); `name` alone when that is unknown.
std::string siblingPath(const std::string& name);
// Replaces this process by the program `name` next to it (or on PATH), with `args`; sets status on failure.
void execSibling(const std::string& name, const std::vector<std::string>& args, int& status);
// `smx <name> ...`: execs the sibling `program` with the remaining arguments (its own --help too).
void addSiblingCommand(CLI::App& app, const std::string& name, const std::string& description,
                       const std::string& program, int& status);
void addSet(CLI::App* component, int& status); // smx component set
void addSwap(CLI::App& app, int& status);
void addSecurity(CLI::App& app, int& status);
void addAgent(CLI::App& app, int& status);

}  // namespace smx::cli
