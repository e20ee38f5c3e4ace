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

}  // namespace smx::cli
