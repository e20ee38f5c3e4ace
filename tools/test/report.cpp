#include "report.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace smx::test {
namespace {

std::string xml(const std::string& s)
{
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\n': out += "&#10;"; break;
            default:
                if (static_cast<unsigned char>(c) < 0x20 && c != '\t') continue;
                out += c;
        }
    }
    return out;
}

std::string indent(const std::string& s)
{
    std::string out = "      ";
    for (const char c : s) out += c == '\n' ? std::string("\n      ") : std::string(1, c);
    return out;
}

}  // namespace

std::string stepLine(const StepReport& r)
{
    if (r.result == StepReport::Result::NotRun) return fmt::format("  - {} {} (not run)", r.index, r.label);
    const bool ok = r.result == StepReport::Result::Passed;
    std::string line = fmt::format("  {} {} {} ({:.1f} s)", ok ? "\u2713" : "\u2717", r.index, r.label, r.seconds);
    if (!r.detail.empty()) line += ": " + r.detail;
    if (!ok && !r.why.empty()) line += "\n" + indent(r.why);
    return line;
}

std::string summaryLine(const std::vector<StepReport>& steps, double seconds)
{
    size_t passed = 0, failed = 0, notRun = 0;
    for (const StepReport& r : steps) {
        passed += r.result == StepReport::Result::Passed;
        failed += r.result == StepReport::Result::Failed;
        notRun += r.result == StepReport::Result::NotRun;
    }
    return fmt::format("{} steps, {} passed, {} failed{} ({:.1f} s)", steps.size(), passed, failed,
                       notRun ? fmt::format(", {} not run", notRun) : "", seconds);
}

void writeJunit(const std::string& file, const std::string& suite, const std::string& scriptFile,
                const std::vector<StepReport>& steps, double seconds, const std::string& systemOut)
{
    std::error_code ec;
    const auto dir = std::filesystem::path(file).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir, ec);
    std::ofstream out(file);
    if (!out) throw std::runtime_error("cannot write " + file);
    size_t failures = 0, skipped = 0;
    for (const StepReport& r : steps) {
        failures += r.result == StepReport::Result::Failed;
        skipped += r.result == StepReport::Result::NotRun;
    }
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out << fmt::format("<testsuites tests=\"{}\" failures=\"{}\" time=\"{:.3f}\">\n", steps.size(), failures, seconds);
    out << fmt::format("  <testsuite name=\"{}\" tests=\"{}\" failures=\"{}\" errors=\"0\" skipped=\"{}\" time=\"{:.3f}\" "
                       "file=\"{}\">\n",
                       xml(suite), steps.size(), failures, skipped, seconds, xml(scriptFile));
    for (const StepReport& r : steps) {
        out << fmt::format("    <testcase classname=\"{}\" name=\"{}\" time=\"{:.3f}\"", xml(suite),
                           xml(fmt::format("{} {}", r.index, r.label)), r.seconds);
        if (r.result == StepReport::Result::Passed) {
            out << ">\n";
            if (!r.detail.empty()) out << "      <system-out>" << xml(r.detail) << "</system-out>\n";
            out << "    </testcase>\n";
        } else if (r.result == StepReport::Result::NotRun) {
            out << ">\n      <skipped message=\"not run: an earlier step failed\"/>\n    </testcase>\n";
        } else {
            const std::string message = r.why.empty() ? r.detail : r.why;
            out << fmt::format(">\n      <failure message=\"{}\">{}</failure>\n    </testcase>\n", xml(message),
                               xml(r.detail + (r.detail.empty() ? "" : "\n") + r.why));
        }
    }
    if (!systemOut.empty()) out << "    <system-out>" << xml(systemOut) << "</system-out>\n";
    out << "  </testsuite>\n</testsuites>\n";
}

}  // namespace smx::test
