// smx_eval push-verification: the LCCP + push-verification loop over scenes and seeds, in-process.
#pragma once

#include <string>

namespace smx::eval {

struct PushVerificationOptions
{
    int seeds = 3;
    std::string scenes = "config/scenes/*.yaml"; // a glob of scene files
    std::string out = "eval_out/push_verification";
    int pushes = 3; // verified pushes per run
    std::string lccp_implementation = "pcl"; // LccpParams::implementation: "pcl" or "organized"
    bool pictures = false; // also PNGs per run: input, ground truth, LCCP labels, verified object after each push
};

inline constexpr int kOk = 0;
inline constexpr int kFailure = 1;
inline constexpr int kBadInput = 2;

// Runs the evaluation, prints the table and summary to stdout, progress to stderr, writes <out>/report.json.
// Returns an exit status (kBadInput: no scene matches, bad scene file, bad option).
int runPushVerification(const PushVerificationOptions& o);

} // namespace smx::eval
