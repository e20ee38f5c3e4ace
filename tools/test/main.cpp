// smx_test (also `smx test`): runs a YAML test script (tools/test/README.md): launches scenarios,
// waits for states and messages, publishes, swaps, sets properties, kills processes and checks
// what flows, each step with its own timeout and no fixed sleeps. Prints one line per step and a
// summary, writes JUnit XML. Exit 0: every step passed, 1: a step failed, 2: a bad script.
#include "context.h"
#include "report.h"
#include "script.h"
#include "steps.h"

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace smx::test;

namespace {

constexpr int kOk = 0, kFailure = 1, kBadScript = 2;

struct Options
{
    std::string script;
    std::string junit;
    std::optional<int> domain;
    bool keep = false;
};

int run(const Options& o)
{
    Vars vars;
    const std::string tmp = fmt::format("{}/smx_test_{}_{}", fs::temp_directory_path().string(),
                                        fs::path(o.script).stem().string(), ::getpid());
    vars.fixed = {{"tmp", tmp}, {"build_dir", SMX_BUILD_DIR}, {"source_dir", SMX_SOURCE_DIR}};
    Script script;
    try {
        script = loadScript(o.script, vars);
    } catch (const ScriptError& e) {
        std::cerr << e.what() << "\n";
        return kBadScript;
    }
    const int domain = o.domain ? *o.domain : script.domain ? *script.domain : 100 + ::getpid() % 100;
    vars.fixed["domain"] = std::to_string(domain);
    std::error_code ec;
    fs::remove_all(tmp, ec);
    fs::create_directories(tmp);
    std::cout << fmt::format("smx test: {} ({}): {} steps, domain {}", script.name, o.script, script.steps.size(),
                             domain)
              << std::endl;

    const auto start = Clock::now();
    const auto scriptDeadline = start + std::chrono::milliseconds(int64_t(script.timeout * 1000));
    std::vector<StepReport> reports;
    std::string logs;
    bool failed = false;
    {
        Context ctx(script, vars, domain);
        for (const Step& step : script.steps) {
            const StepKind& kind = *findStepKind(step.kind);
            const Opts opts(step.options, step.key, script.file, script.dir, vars, true);
            StepReport r;
            r.index = step.index;
            try {
                r.label = kind.label(opts);
            } catch (const std::exception&) {
                r.label = step.kind;
            }
            if (failed) {
                reports.push_back(r);
                std::cout << stepLine(r) << std::endl;
                continue;
            }
            const auto t0 = Clock::now();
            const double timeout = opts.num("timeout", kind.timeout);
            const auto deadline = std::min(scriptDeadline, t0 + std::chrono::milliseconds(int64_t(timeout * 1000)));
            Outcome out;
            try {
                if (t0 >= scriptDeadline) {
                    out = {false, "", fmt::format("the script's timeout ({:.0f} s) is over", script.timeout)};
                } else {
                    out = kind.run(ctx, opts, deadline);
                }
            } catch (const std::exception& e) {
                out = {false, "", e.what()};
            }
            r.seconds = secondsSince(t0);
            r.result = out.ok ? StepReport::Result::Passed : StepReport::Result::Failed;
            r.detail = out.detail;
            r.why = out.why;
            if (!out.ok && Clock::now() >= deadline && r.why.find("timeout") == std::string::npos) {
                r.why += fmt::format("{}(timeout {:.1f} s)", r.why.empty() ? "" : " ", timeout);
            }
            failed = !out.ok;
            reports.push_back(r);
            std::cout << stepLine(r) << std::endl;
        }
        // Everything in the background stops, whatever happened.
        ctx.stopAll();
        for (const Background& b : ctx.background) logs += fmt::format("{} {}: {}\n", b.what, b.name, b.log);
    }
    const double seconds = secondsSince(start);
    std::cout << summaryLine(reports, seconds) << std::endl;
    if (failed) {
        std::cout << "logs (kept):\n";
        for (const std::string_view line : {logs}) std::cout << line;
        std::cout << "  tmp " << tmp << "\n";
    }
    if (!o.junit.empty()) {
        try {
            writeJunit(o.junit, script.name, o.script, reports, seconds, logs);
        } catch (const std::exception& e) {
            std::cerr << "smx test: " << e.what() << "\n";
            return kFailure;
        }
    }
    if (!failed && !o.keep) fs::remove_all(tmp, ec);
    return failed ? kFailure : kOk;
}

}  // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx test: run a YAML test script (steps: launch, wait, watch, expect, publish, set, swap, kill, "
                 "record, stop, run; see tools/test/README.md)"};
    Options o;
    app.add_option("script", o.script, "test script (YAML)")->required();
    app.add_option("--junit", o.junit, "write JUnit XML here");
    app.add_option("--domain", o.domain, "DDS domain id (default: the script's, else 100 + pid % 100)")
        ->check(CLI::Range(0, 232));
    app.add_flag("--keep", o.keep, "keep ${tmp} after a run that passed");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? kOk : kBadScript;
    }
    try {
        return run(o);
    } catch (const std::exception& e) {
        std::cerr << "smx test: error: " << e.what() << "\n";
        return kFailure;
    }
}
