// Pieces shared by the smx_eval evaluations: scene files by glob, the progress bar, timing and the
// median.
#pragma once

#include <smx/simulator/scene.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace smx::eval {

// Regular files matching a glob pattern, sorted.
std::vector<std::string> globFiles(const std::string& pattern);

// The scenes of `pattern` (relative patterns equal to `defaultPattern` are also tried under the
// source tree, so that the defaults work from any directory). Prints the error (no file matches, a
// bad scene file with its file, line and key) and returns nullopt.
struct LoadedScenes
{
    std::vector<std::string> files;
    std::vector<simulator::Scene> scenes; // one per file, named by the file's stem when unnamed
};
std::optional<LoadedScenes> loadScenes(const std::string& pattern, const std::string& defaultPattern);

// "[#####.....] 12/40 what" in place on a terminal (stderr), a line per item otherwise.
void progress(bool tty, size_t done, size_t total, const std::string& what);

using Clock = std::chrono::steady_clock;

// Milliseconds from t0 to now.
double msSince(Clock::time_point t0);

// The median (the mean of the two middle values of an even count); 0 for none.
double median(std::vector<double> v);

}  // namespace smx::eval
