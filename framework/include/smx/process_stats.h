// CPU and resident memory of this or another process, from /proc.
#pragma once

#include <cstdint>
#include <sys/types.h>

namespace smx {

struct ProcessSample
{
    double cpuSeconds = 0;  // user + system
    double wallSeconds = 0; // monotonic clock
    uint64_t rssBytes = 0;
    bool valid = false;
};

ProcessSample sampleProcess(pid_t pid = 0);  // 0: this process
// CPU use between two samples, in percent of one core.
double cpuPercent(const ProcessSample& a, const ProcessSample& b);

}  // namespace smx
