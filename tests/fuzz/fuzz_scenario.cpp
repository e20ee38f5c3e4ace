// Fuzz target: the scenario loader (framework/src/scenario.cpp) on any file. A bad file must give a
// ConfigError; anything else that escapes (another exception, a crash, a sanitizer report) is a bug.
#include "../support/type_table.h"

#include <smx/manifest.h>
#include <smx/scenario.h>

#include <smx/msg/types.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace {

// Types with every kind of property and port the loader checks.
class FuzzCatalog : public smx::test::TypeTable
{
  public:
    FuzzCatalog()
    {
        add("Source", [](smx::ManifestBuilder& b) {
            b.output<smx::msg::PointCloud>("cloud").topic("/default/points");
            b.property("rate_hz", 10.0).unit("Hz").range(0.001, 1000);
            b.property("count", 0).range(0, 1e9);
            b.property("verbose", false);
            b.property("name", "camera");
            b.enumeration("mode", "fast", {"fast", "exact"});
            b.property("weights", std::vector<double>{1.0, 2.0});
            b.property("ids", std::vector<int64_t>{1});
            b.property("tags", std::vector<std::string>{"a"});
        });
        add("Sink", [](smx::ManifestBuilder& b) {
            b.input<smx::msg::PointCloud>("in");
            b.input<smx::msg::Payload>("extra").optional();
            b.output<smx::msg::Payload>("out");
            b.required<std::string>("frame");
            b.property("threshold", 0.5).range(0, 1).dynamic();
        });
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    static const FuzzCatalog catalog;
    // A file of its own per process (includes resolve beside it: "fuzz.yaml" includes itself).
    static const std::string dir = [] {
        std::string d = "/tmp/smx_fuzz_scenario_" + std::to_string(getpid());
        ::mkdir(d.c_str(), 0700);
        return d;
    }();
    const std::string file = dir + "/fuzz.yaml";
    {
        std::ofstream f(file, std::ios::binary | std::ios::trunc);
        f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    }
    // The last line, when it starts with "#set ", is also given as a --set override.
    std::vector<std::string> overrides;
    const std::string text(reinterpret_cast<const char*>(data), size);
    const size_t nl = text.rfind('\n', text.size() > 1 ? text.size() - 2 : 0);
    const std::string last = text.substr(nl == std::string::npos ? 0 : nl + 1);
    if (last.rfind("#set ", 0) == 0) overrides.push_back(last.substr(5));
    try {
        smx::Scenario s = smx::loadScenario(file, catalog, overrides);
        (void)s.processes();
    } catch (const smx::ConfigError& e) {
        // The expected answer to a bad file: it must say where.
        if (e.location().file.empty()) __builtin_trap();
    }
    return 0;
}
