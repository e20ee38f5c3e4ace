// smx test <script.yaml>: declarative integration tests, run by smx_test (next to smx), so that
// PCL (for PCD files) and the message codec stay out of `smx`.
#include "common.h"

namespace smx::cli {

void addTest(CLI::App& app, int& status)
{
    CLI::App* cmd = app.add_subcommand("test", "run a YAML test script (smx test --help)");
    cmd->allow_extras();
    cmd->prefix_command();
    cmd->set_help_flag();  // `smx test --help` is smx_test's help
    cmd->callback([cmd, &status] { execSibling("smx_test", cmd->remaining(), status); });
}

}  // namespace smx::cli
