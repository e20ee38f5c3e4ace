// A test script of `smx test`: its YAML, checked as a whole before anything runs, and the options of
// its steps with their substitutions (${tmp}, ${script_dir}, ${build_dir}, ${source_dir},
// ${domain}, ${env:NAME}; ${<as>.<key>} from an earlier step's results, when the step runs).
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::test {

// "file:line:column: key: message", as the scenario loader's errors.
class ScriptError : public std::runtime_error
{
  public:
    ScriptError(const std::string& file, const YAML::Mark& mark, const std::string& key, const std::string& message);
};

// Substitutions. Fixed ones are known when the script is read; results come from steps with `as:`.
class Vars
{
  public:
    std::map<std::string, std::string> fixed;                          // tmp, script_dir, ...
    std::map<std::string, std::map<std::string, std::string>> results; // as-name -> key -> value
    std::set<std::string> declared;                                    // as-names of the steps read so far
    std::map<std::string, std::string> named;                          // launch/record/watch names -> step kind

    // Expands every ${...} in `text`. `running` false (while the script is read): references to
    // results stay as they are, but must name an earlier step's `as:`. Throws std::runtime_error.
    std::string expand(const std::string& text, bool running) const;
    // Whether `text` still holds a reference to a result (so it cannot be checked yet).
    static bool hasResultRef(const std::string& text);
};

// The options of one step, read with substitutions; type errors throw ScriptError with the place.
class Opts
{
  public:
    Opts(YAML::Node node, std::string key, const std::string& file, const std::string& dir, const Vars& vars,
         bool running);

    bool has(const std::string& name) const;
    const YAML::Node& node() const { return node_; }
    YAML::Node get(const std::string& name) const { return node_[name]; }
    std::string key(const std::string& name) const { return key_ + "." + name; }
    [[noreturn]] void fail(const std::string& name, const std::string& message) const;
    [[noreturn]] void failAt(const YAML::Node& n, const std::string& key, const std::string& message) const;

    std::string str(const std::string& name, const std::string& fallback = "") const;
    std::string requiredStr(const std::string& name) const;
    double num(const std::string& name, double fallback) const;
    std::optional<double> optNum(const std::string& name) const;
    bool flag(const std::string& name, bool fallback) const;
    std::vector<std::string> strings(const std::string& name) const; // a list, or one scalar
    // A file option: relative paths are relative to the script's directory.
    std::string path(const std::string& name) const;
    std::string resolvePath(const std::string& p) const;
    // A deep copy of the option with every scalar expanded (conditions, inline messages).
    YAML::Node tree(const std::string& name) const;
    YAML::Node expandTree(const YAML::Node& n) const;
    std::string expand(const std::string& text, const YAML::Node& where, const std::string& key) const;
    bool running() const { return running_; }
    const Vars& vars() const { return vars_; }

  private:
    YAML::Node node_;
    std::string key_;
    std::string file_;
    std::string dir_;
    const Vars& vars_;
    bool running_;
};

struct Step
{
    int index = 0;         // 1-based
    std::string kind;      // launch, wait, ...
    YAML::Node options;    // the value of the step key (a map, or a scalar for `stop`)
    std::string key;       // "steps[3].wait", for errors
    YAML::Mark mark;
};

struct Script
{
    std::string file;      // as given
    std::string dir;       // its directory (absolute)
    std::string name;
    double timeout = 300;  // s, the whole script
    std::optional<int> domain;
    std::vector<Step> steps;
};

// Reads and checks the script, each step's options included. Throws ScriptError.
Script loadScript(const std::string& file, Vars& vars);

}  // namespace smx::test
