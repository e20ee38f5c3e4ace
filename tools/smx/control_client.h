// Control requests on smx/control, answered by the host that runs the target component on
// smx/control/reply. Commands: "set" (args: property = value), "swap" (args: type, library;
// both optional). Used by `smx component set`, `smx swap` and `smx test`.
#pragma once

#include <smx/dds.h>

#include <smx/msg/types.h>

#include <optional>

namespace smx::cli {

// Sends `request` (its header source and seq are filled in) again every 0.3 s until a host
// answers or `timeoutS` passes; hosts carry out a request once, however often it arrives.
std::optional<msg::ControlReply> controlRequest(dds::Participant& participant, msg::Control request, double timeoutS);

// A `smx <command>` run: the request on the resolved domain, then on stdout
// "<target>: <okPrefix><the host's message>" (exit 0), or on stderr the host's refusal (exit
// `refusedExit`) or that no host answered (exit 1).
int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit);

}  // namespace smx::cli
