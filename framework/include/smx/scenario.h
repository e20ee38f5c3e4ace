// Scenario files: which components run, in which processes, with which properties and topics.
// The whole file (with its includes and command-line overrides) is validated before anything starts.
#pragma once

#include <smx/manifest.h>
#include <smx/property.h>

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx {

struct SourceLocation
{
    std::string file;  // as given, or "command line"
    int line = 0;      // 1-based; 0 when unknown
    int column = 0;    // 1-based; 0 when unknown
};

// A bad scenario: "<file>:<line>:<column>: <key>: <message>" in one line. Exit status 2.
class ConfigError : public std::runtime_error
{
  public:
    ConfigError(SourceLocation loc, std::string key, std::string message);
    const SourceLocation& location() const { return loc_; }
    const std::string& key() const { return key_; }
    const std::string& message() const { return message_; }

  private:
    SourceLocation loc_;
    std::string key_;
    std::string message_;
};

enum class RestartPolicy { Never, OnFailure, Always };
std::string toString(RestartPolicy p);

struct ComponentConfig
{
    std::string name;
    std::string type;
    std::string process;                              // default: the component's name
    std::map<std::string, PropertyValue> properties;  // every declared property, defaults filled in
    std::map<std::string, std::string> inputs;        // port -> topic, every declared input
    std::map<std::string, std::string> outputs;       // port -> topic, every declared output
    std::map<std::string, std::string> qos;           // `qos:` port -> reader/writer profile of the QoS file
    RestartPolicy restart = RestartPolicy::Never;
    // `deadline:` s an input callback or timer may run before the component is reported `stalled`
    // (0: never).
    double deadline = kDefaultDeadline;
    static constexpr double kDefaultDeadline = 5.0;
    SourceLocation location;                          // of the component's entry
};

struct Scenario
{
    std::string name;
    std::string file;             // the top-level file
    std::optional<int> domain;    // `domain:` key
    std::vector<ComponentConfig> components;  // in file order (includes first, where they stand)
    // `hosts: {<agent>: [groups]}`: process groups started by the `smx agent` of that name (another
    // machine, a network namespace); the others run where `smx run` runs. group -> agent.
    std::map<std::string, std::string> hostOf;
    // `security: DIR`: run with DDS Security, as `smx run --secure DIR` (relative to the scenario file;
    // --secure overrides it). Empty: off.
    std::string security;
    SourceLocation securityAt;
    // `end_when_done: <component> | [components]` of the top-level file (an included file's is not
    // applied, as its `scenario:` name): once each of them says it is done (its metric
    // `done` is `true`, Component::setDone), `smx run` lets the flow drain, stops the hosts and exits 0.
    std::vector<std::string> endWhenDone;
    SourceLocation endWhenDoneAt;

    // Process groups in order of first appearance.
    std::vector<std::string> processes() const;
    std::vector<const ComponentConfig*> componentsIn(const std::string& process) const;
    const ComponentConfig* find(const std::string& component) const;
};

// Where component types come from (the plugin registry, or a fixed list in tests).
class TypeCatalog
{
  public:
    virtual ~TypeCatalog() = default;
    virtual const Manifest* find(const std::string& type) const = 0;
    virtual std::vector<std::string> types() const = 0;
};

// Loads and validates `path`. `overrides` are "<component>.<property>=<value>" from --set.
// Throws ConfigError on the first problem.
Scenario loadScenario(const std::string& path, const TypeCatalog& catalog,
                      const std::vector<std::string>& overrides = {});

}  // namespace smx
