// `smx component set` and `smx swap` over the control protocol (smx/control.h).
#pragma once

#include <smx/client.h>
#include <smx/control.h>

#include <optional>
#include <string>

namespace smx::cli {

// A `smx <command>` run: the request on the resolved domain, then on stdout
// "<target>: <okPrefix><the host's message>" (exit 0), or on stderr the host's refusal (exit
// `refusedExit`) or that no host answered (exit 1).
// A Control request: `command` for the component `target`, no arguments yet.
msg::Control makeControl(const std::string& target, const std::string& command);
// Appends the argument key=value to a Control request.
void addArgument(msg::Control& request, const std::string& key, const std::string& value);

int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit);

}  // namespace smx::cli
