// The step kinds of a test script: their options, how each is checked when the script is read,
// how it is shown, and how it runs.
#pragma once

#include "context.h"
#include "script.h"

#include <string>
#include <vector>

namespace smx::test {

struct StepKind
{
    std::string name;
    std::vector<std::string> keys; // options besides `timeout` and `as`
    double timeout;                // default, s
    // Reads every option (throws ScriptError) and declares names (`as:`, `name:`) in opts' vars.
    void (*check)(const Opts&, Vars&);
    std::string (*label)(const Opts&);
    Outcome (*run)(Context&, const Opts&, Clock::time_point deadline);
};

const StepKind* findStepKind(const std::string& name);
std::vector<std::string> stepKindNames();

// The step kinds, by file.
std::vector<StepKind> processSteps(); // launch, kill, record, stop, run
std::vector<StepKind> flowSteps();    // wait, watch, expect
std::vector<StepKind> controlSteps(); // publish, set, swap
std::vector<StepKind> compareSteps(); // compare

}  // namespace smx::test
