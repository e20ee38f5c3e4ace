// A host process: runs the components of one process group of a scenario and owns their DDS
// readers and writers. `smx host` is a thin command around it; tests and benchmarks embed it.
#pragma once

#include <smx/component.h>
#include <smx/scenario.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace smx {

class Host
{
  public:
    // Components of `process` must have their types in the Registry (plugins loaded).
    Host(const Scenario& scenario, std::string process, int domain);
    ~Host();
    Host(const Host&) = delete;
    Host& operator=(const Host&) = delete;

    // Creates the ports, instantiates the components and runs onInit. A component that fails
    // goes to `failed`; the others go on. Throws only when DDS itself cannot be set up.
    void start();
    // onExit in reverse order, then deletes the DDS entities. Idempotent. A component whose callback
    // still runs (stalled) after a grace of 0.5 s is left behind, with its thread and ports: then
    // false, and the process should exit (std::_Exit) rather than wait for it.
    bool stop();
    // The components left behind by stop(), with what they were running.
    std::vector<std::string> abandoned() const;

    State state(const std::string& component) const;
    // The instance, for embedding (tests, benchmarks); nullptr when unknown.
    Component* instance(const std::string& component) const;

    struct Impl; // private to host.cpp

  private:
    std::unique_ptr<Impl> impl_;
};

// Blocks SIGINT and SIGTERM in the calling thread (and the threads it starts later), so that
// `waitForStopSignal` can take them. Call first thing in main().
void blockStopSignals();
// Waits for SIGINT or SIGTERM; returns the signal number.
int waitForStopSignal();

}  // namespace smx
