// smx swap <component> [--type T] [--library file]: hot swap over smx/control. The host that runs
// the component loads the library from a fresh copy (so rebuilt code really is what runs) and
// replaces the instance between two messages; the ports and their DDS endpoints stay.
#include "common.h"
#include "control_client.h"

#include <fmt/format.h>

#include <filesystem>
#include <iostream>

namespace smx::cli {
namespace {

struct SwapOptions
{
    std::string component;
    std::string type;
    std::string library;
    std::optional<int> domain;
    double timeout = 30.0;
};

int swap(const SwapOptions& o)
{
    msg::Control c = makeControl(o.component, "swap");
    if (!o.type.empty()) addArgument(c, "type", o.type);
    if (!o.library.empty()) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(o.library, ec)) {
            std::cerr << fmt::format("smx swap: --library {}: no such file\n", o.library);
            return kBadInput;
        }
        addArgument(c, "library", std::filesystem::absolute(o.library).lexically_normal().string()); // the host's cwd may differ
    }
    return runControlCommand("swap", std::move(c), o.domain, o.timeout, "swapped ", kFailure);
}

}  // namespace

void addSwap(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("swap", "Replace a running component's instance by new code, keeping its ports (hot swap)");
    static SwapOptions o;
    cmd->add_option("component", o.component, "component name")->required();
    cmd->add_option("--type", o.type, "component type of the new instance (default: the running one's)");
    cmd->add_option("--library", o.library,
                    "plugin file to load the type from (default: a fresh copy of the file the running type came from)");
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_option("--timeout", o.timeout, "seconds to wait for the answer")->default_val(30.0)->check(CLI::Range(0.1, 600.0));
    cmd->callback([&status] { status = swap(o); });
}

}  // namespace smx::cli
