// The measured side of the LCCP benchmark: the real LccpSegmenter component in its own
// `smx host --scenario F --process segmenter` process, fed over DDS from here.
// DDS stays in lccp_component_client.cpp; this header only has plain data.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace smx::bench {

struct ComponentRun
{
    double endToEndMs = 0;   // write() of the PointCloud here until both outputs were taken here
    double labelsMs = 0;     // ... until the LabeledPointCloud was taken
    double segmentsMs = 0;   // ... until the SegmentGraph was taken
    double componentMs = -1; // the component's own `last_ms` metric for this cloud (-1: not seen)
    size_t segments = 0;     // segments in the SegmentGraph
    long minorFaults = 0;    // of the host process (all its threads), write() until both outputs taken
};

class LccpComponentClient
{
  public:
    struct Config
    {
        int domain = 160;
        std::string tmpDir;    // the generated scenario and the host's log go here
        std::string smxBinary; // build/bin/smx
        std::string preset = "P1";
        bool removeGroundPlane = true;
        std::chrono::seconds timeout{30};
    };

    // Starts the host and waits until the component is connected and every reader and writer here
    // has matched. Throws with the host's log when it cannot.
    explicit LccpComponentClient(const Config& config);
    ~LccpComponentClient();
    LccpComponentClient(const LccpComponentClient&) = delete;
    LccpComponentClient& operator=(const LccpComponentClient&) = delete;

    // The cloud every run() publishes (organized, camera frame; NaN where nothing was seen).
    void setCloud(uint32_t width, uint32_t height, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb);
    // Publishes the cloud once and waits for both outputs, then for the component's status that
    // carries this cloud's `last_ms` (the host publishes status once a second). Throws on timeout.
    ComponentRun run();

    int pid() const;
    const std::string& log() const;
    // The component's log line that shows its parameters ("LCCP v=... s=...").
    std::string parametersLine() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace smx::bench
