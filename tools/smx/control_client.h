// Control requests on smx/control, answered by the host that runs the target component on
// smx/control/reply. Commands: "set" (args: property = value), "swap" (args: type, library;
// both optional). Used by `smx component set`, `smx swap` and `smx test`.
#pragma once

#include <smx/dds.h>

#include <smx/msg/types.h>

#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace smx::cli {

// A request writer and a reply reader that stay, for a program that sends many requests (smx run to
// its agents): no new endpoints to discover per request, which across a slow or lossy link can take
// longer than the request's timeout. One request at a time.
class ControlClient
{
  public:
    explicit ControlClient(dds::Participant& participant);
    ~ControlClient();
    ControlClient(const ControlClient&) = delete;
    ControlClient& operator=(const ControlClient&) = delete;
    // Sends `request` (its header source and seq are filled in) again every 0.3 s until a host
    // answers or `timeoutS` passes; hosts carry out a request once, however often it arrives.
    std::optional<msg::ControlReply> request(msg::Control request, double timeoutS);

  private:
    class Replies;
    dds::Participant& participant_;
    std::string source_;
    std::unique_ptr<Replies> replies_;
    dds::fdds::DataReader* reader_ = nullptr;
    dds::fdds::DataWriter* writer_ = nullptr;
    std::mutex requestMutex_;
};

// One request with endpoints of its own (ControlClient::request).
std::optional<msg::ControlReply> controlRequest(dds::Participant& participant, msg::Control request, double timeoutS);

// A `smx <command>` run: the request on the resolved domain, then on stdout
// "<target>: <okPrefix><the host's message>" (exit 0), or on stderr the host's refusal (exit
// `refusedExit`) or that no host answered (exit 1).
int runControlCommand(const std::string& command, msg::Control request, std::optional<int> domain, double timeoutS,
                      const std::string& okPrefix, int refusedExit);

}  // namespace smx::cli
