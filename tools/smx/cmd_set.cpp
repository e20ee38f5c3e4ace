// smx component set <component> <property>=<value>...: a Control request on smx/control, answered
// by the host that runs the component on smx/control/reply. Any participant on the domain can ask.
#include "common.h"
#include "control_client.h"

#include <smx/domain.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <iostream>
#include <optional>

namespace smx::cli {
namespace {

struct SetOptions
{
    std::string component;
    std::vector<std::string> assignments;
    std::optional<int> domain;
    double timeout = 5.0;
};

int set(const SetOptions& o)
{
    msg::Control c = makeControl(o.component, "set");
    for (const std::string& a : o.assignments) {
        const auto eq = a.find('=');
        if (eq == std::string::npos || eq == 0) {
            std::cerr << fmt::format("smx component set: '{}': expected <property>=<value>\n", a);
            return kBadInput;
        }
        addArgument(c, a.substr(0, eq), a.substr(eq + 1));
    }
    return runControlCommand("component set", std::move(c), o.domain, o.timeout, "", kBadInput);
}

}  // namespace

void addSet(CLI::App* component, int& status)
{
    auto* cmd = component->add_subcommand(
        "set", "Change dynamic properties of a running component (validated like scenario values)");
    static SetOptions o;
    cmd->add_option("component", o.component, "component name")->required();
    cmd->add_option("assignments", o.assignments, "<property>=<value> ...")->required();
    cmd->add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    cmd->add_option("--timeout", o.timeout, "seconds to wait for the answer")->default_val(5.0)->check(CLI::Range(0.1, 600.0));
    cmd->callback([&status] { status = set(o); });
}

}  // namespace smx::cli
