// smx validate, smx component list, smx component describe.
#include "common.h"

#include <fmt/format.h>

#include <iostream>

namespace smx::cli {

void addValidate(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("validate", "Check a scenario file (and its includes) without starting anything");
    static std::string file;
    static std::vector<std::string> overrides;
    cmd->add_option("scenario", file, "scenario YAML file")->required();
    cmd->add_option("--set", overrides, "override a property: <component>.<property>=<value>");
    cmd->callback([&status] {
        loadPluginsOrWarn();
        auto s = loadScenarioOrReport(file, overrides);
        if (!s) {
            status = kBadInput;
            return;
        }
        std::cout << fmt::format("{}: ok: scenario '{}', {} components in {} processes\n", file, s->name,
                                 s->components.size(), s->processes().size());
    });
}

void addComponent(CLI::App& app, int& status)
{
    auto* cmd = app.add_subcommand("component", "Component types found on the plugin path");
    cmd->require_subcommand(1);
    auto* list = cmd->add_subcommand("list", "List every component type with its description");
    list->callback([] {
        loadPluginsOrWarn();
        const Registry& r = Registry::instance();
        for (const std::string& type : r.types()) {
            const Manifest* m = r.find(type);
            std::cout << fmt::format("{:<22} {}\n", type, m->description);
        }
    });
    auto* describe = cmd->add_subcommand("describe", "Ports, properties and a scenario snippet of a type");
    static std::string type;
    describe->add_option("type", type, "component type")->required();
    describe->callback([&status] {
        loadPluginsOrWarn();
        const Manifest* m = Registry::instance().find(type);
        if (!m) {
            std::string known;
            for (const std::string& t : Registry::instance().types()) known += (known.empty() ? "" : ", ") + t;
            std::cerr << fmt::format("smx: unknown component type '{}' (known: {})\n", type, known);
            status = kBadInput;
            return;
        }
        std::cout << describeManifest(*m);
    });
    addSet(cmd, status);
}

}  // namespace smx::cli
