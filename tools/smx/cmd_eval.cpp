// smx eval ...: runs smx_eval (next to this binary) with the remaining arguments, so that PCL and
// Bullet, which the evaluations need, stay out of `smx` itself (it is also the host process).
#include "common.h"

#include <csignal>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace smx::cli {

void addEval(CLI::App& app, int& status)
{
    CLI::App* cmd = app.add_subcommand("eval", "offline evaluations (smx eval push-verification --help)");
    cmd->allow_extras();
    cmd->prefix_command();
    cmd->set_help_flag();  // `smx eval ... --help` is smx_eval's help
    cmd->callback([cmd, &status] {
        std::error_code ec;
        const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
        const std::string exe = (ec ? std::filesystem::path("smx_eval") : self.parent_path() / "smx_eval").string();
        std::vector<std::string> args{exe};
        for (const std::string& a : cmd->remaining()) args.push_back(a);
        std::vector<char*> argv;
        for (std::string& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        // main() blocked SIGINT and SIGTERM for sigwait; the signal mask survives exec.
        sigset_t none;
        sigemptyset(&none);
        sigprocmask(SIG_SETMASK, &none, nullptr);
        ::execv(exe.c_str(), argv.data());
        std::cerr << "smx: error: cannot run " << exe << ": " << std::strerror(errno) << "\n";
        status = kFailure;
    });
}

}  // namespace smx::cli
