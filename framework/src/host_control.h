// The control service of a host (private): Control requests for its components ("set", "swap")
// and for "host/<process>" ("drain"), answered over smx::ControlServer (smx/control.h).
#pragma once

#include "runner.h"

#include <smx/control.h>

#include <memory>
#include <string>
#include <vector>

namespace smx::detail {

class HostControl
{
  public:
    using Runners = std::vector<std::unique_ptr<ComponentRunner>>;
    // Serves from now on; `runners` are the host's, which outlive this.
    HostControl(dds::Participant& participant, std::string process, const Runners& runners);
    // After this no request is handled (waits for one being handled).
    void stop() { server_.stop(); }

  private:
    // A request for one of this host's components or for the host; false when it is for neither.
    bool handle(const msg::Control& c, msg::ControlReply& reply);
    // "swap": args type and library (both optional); see smx swap.
    void swap(ComponentRunner& runner, const msg::Control& c, msg::ControlReply& reply);
    // "drain" to "host/<process>": the end of a scenario (smx run, end_when_done). Answers once none
    // of this host's components has anything left to do (no callback running or queued, no sample
    // waiting in an input; seen twice, 50 ms apart) and every output's readers have acknowledged what
    // it wrote: what this host was sent is processed, what it wrote is with its readers. Arg timeout_s.
    void drain(const msg::Control& c, msg::ControlReply& reply);

    std::string process_;
    const Runners& runners_;
    ControlServer server_;  // last: its requests use the above
};

}  // namespace smx::detail
