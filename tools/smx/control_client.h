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
int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit);

}  // namespace smx::cli
