#include <smx/process_stats.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace smx {

ProcessSample sampleProcess(pid_t pid)
{
    ProcessSample s;
    const std::string dir = pid == 0 ? "/proc/self" : "/proc/" + std::to_string(pid);
    std::ifstream stat(dir + "/stat");
    std::string line;
    if (!std::getline(stat, line)) return s;
    // Fields after the command name (which may contain spaces), see proc(5).
    auto close = line.rfind(')');
    if (close == std::string::npos) return s;
    std::istringstream rest(line.substr(close + 2));
    std::string field;
    unsigned long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) utime = std::stoul(field);
        if (i == 15) stime = std::stoul(field);
    }
    const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
    s.cpuSeconds = (utime + stime) / tick;
    std::ifstream statm(dir + "/statm");
    unsigned long size = 0, resident = 0;
    statm >> size >> resident;
    s.rssBytes = static_cast<uint64_t>(resident) * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
    s.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    s.valid = true;
    return s;
}

double cpuPercent(const ProcessSample& a, const ProcessSample& b)
{
    double wall = b.wallSeconds - a.wallSeconds;
    if (!a.valid || !b.valid || wall <= 0) return 0;
    return 100.0 * (b.cpuSeconds - a.cpuSeconds) / wall;
}

}  // namespace smx
