// smx test <script.yaml>: declarative integration tests, run by smx_test (next to smx), so that
// PCL (for PCD files) and the message codec stay out of `smx`.
#include "common.h"

namespace smx::cli {

void addTest(CLI::App& app, int& status)
{
    addSiblingCommand(app, "test", "run a YAML test script (smx test --help)", "smx_test", status);
}

}  // namespace smx::cli
