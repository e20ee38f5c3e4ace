// What `smx test` prints and the JUnit XML it writes.
#pragma once

#include <string>
#include <vector>

namespace smx::test {

struct StepReport
{
    int index = 0;
    std::string label;
    enum class Result { Passed, Failed, NotRun } result = Result::NotRun;
    double seconds = 0;
    std::string detail;
    std::string why;
};

// "  ✓ 3 wait segmenter connected (1.2 s): ..." (and the reason under a failure).
std::string stepLine(const StepReport& r);
// "N steps, M passed, K failed (T s)".
std::string summaryLine(const std::vector<StepReport>& steps, double seconds);
// One testsuite for the script, one testcase per step. Throws std::runtime_error if it cannot write.
void writeJunit(const std::string& file, const std::string& suite, const std::string& scriptFile,
                const std::vector<StepReport>& steps, double seconds, const std::string& systemOut);

}  // namespace smx::test
