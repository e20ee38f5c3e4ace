// smx: run scenarios, host components, inspect components and topics.
#include "common.h"

#include <smx/host.h>

#include <iostream>

namespace smx::cli {
void addConvert(CLI::App& app, int& status); // cmd_convert.cpp
}

int main(int argc, char** argv)
{
    // Stop signals are taken synchronously (sigwait) by the commands that run until stopped.
    smx::blockStopSignals();
    CLI::App app{"smx: a component framework over Fast DDS"};
    app.require_subcommand(1);
    int status = smx::cli::kOk;
    smx::cli::addRun(app, status);
    smx::cli::addHost(app, status);
    smx::cli::addValidate(app, status);
    smx::cli::addComponent(app, status);
    smx::cli::addTopic(app, status);
    smx::cli::addEval(app, status);
    smx::cli::addMonitor(app, status);
    smx::cli::addDashboard(app, status);
    smx::cli::addView(app, status);
    smx::cli::addRecord(app, status);
    smx::cli::addReplay(app, status);
    smx::cli::addConvert(app, status);
    smx::cli::addTest(app, status);
    smx::cli::addSwap(app, status);
    smx::cli::addSecurity(app, status);
    smx::cli::addAgent(app, status);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return smx::cli::kBadInput;
    } catch (const std::exception& e) {
        std::cerr << "smx: error: " << e.what() << "\n";
        return smx::cli::kFailure;
    }
    return status;
}
