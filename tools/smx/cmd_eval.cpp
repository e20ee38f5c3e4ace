// smx eval ... and smx view ...: run smx_eval and smx_view (next to this binary) with the remaining
// arguments, so that PCL, Bullet and OpenCV stay out of `smx` itself (it is also the host process).
#include "common.h"

#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace smx::cli {

std::string siblingPath(const std::string& name)
{
    std::error_code ec;
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
    return (ec ? std::filesystem::path(name) : self.parent_path() / name).string();
}

void execSibling(const std::string& name, const std::vector<std::string>& args, int& status)
{
    const std::string exe = siblingPath(name);
    std::vector<std::string> all{exe};
    all.insert(all.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : all) argv.push_back(a.data());
    argv.push_back(nullptr);
    // main() blocked SIGINT and SIGTERM for sigwait; the signal mask survives exec.
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    ::execv(exe.c_str(), argv.data());
    std::cerr << "smx: error: cannot run " << exe << ": " << std::strerror(errno) << "\n";
    status = kFailure;
}

void addSiblingCommand(CLI::App& app, const std::string& name, const std::string& description,
                       const std::string& program, int& status)
{
    CLI::App* cmd = app.add_subcommand(name, description);
    cmd->allow_extras();
    cmd->prefix_command();
    cmd->set_help_flag();  // `smx <name> ... --help` is the program's help
    cmd->callback([cmd, program, &status] { execSibling(program, cmd->remaining(), status); });
}

void addEval(CLI::App& app, int& status)
{
    addSiblingCommand(app, "eval", "offline evaluations (smx eval push-verification --help)", "smx_eval", status);
}

void addView(CLI::App& app, int& status)
{
    addSiblingCommand(app, "view", "a point cloud, labeled cloud or image topic to PNG (smx view --help)", "smx_view",
                      status);
}

}  // namespace smx::cli
