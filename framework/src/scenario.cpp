#include <smx/scenario.h>

#include <smx/dds.h>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <sstream>

namespace smx {

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kTopKeys = {"scenario", "domain",   "include",      "components",
                                           "hosts",    "security", "end_when_done"};
const std::vector<std::string> kComponentKeys = {"name",   "type",    "process", "properties",
                                                 "inputs", "outputs", "restart", "deadline", "qos"};

std::string join(const std::vector<std::string>& items, const std::string& sep = ", ")
{
    std::string out;
    for (const auto& item : items) out += (out.empty() ? "" : sep) + item;
    return out;
}

std::string oneLine(std::string s)
{
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

std::string formatError(const SourceLocation& loc, const std::string& key, const std::string& message)
{
    std::string out = loc.file;
    if (loc.line > 0) out += ":" + std::to_string(loc.line);
    if (loc.line > 0 && loc.column > 0) out += ":" + std::to_string(loc.column);
    out += ": ";
    if (!key.empty()) out += key + ": ";
    return oneLine(out + message);
}

SourceLocation locate(const std::string& file, const YAML::Mark& mark)
{
    SourceLocation loc{file, 0, 0};
    if (mark.line >= 0) {
        loc.line = mark.line + 1;
        loc.column = mark.column + 1;
    }
    return loc;
}

std::string where(const SourceLocation& loc)
{
    return loc.line > 0 ? loc.file + ":" + std::to_string(loc.line) : loc.file;
}

std::string subKey(const std::string& prefix, const std::string& key)
{
    return prefix.empty() ? key : prefix + "." + key;
}

bool isIdentifier(const std::string& s)
{
    static const std::regex re("[A-Za-z0-9_]+");
    return std::regex_match(s, re);
}

// Empty when `topic` is a valid topic name, else what is wrong with it.
std::string topicProblem(const std::string& topic)
{
    static const std::regex chars("[A-Za-z0-9_/]*");
    if (topic.empty() || topic[0] != '/') return "topic '" + topic + "' must start with '/'";
    if (!std::regex_match(topic, chars)) return "topic '" + topic + "' may only contain letters, digits, '_' and '/'";
    if (topic.find("//") != std::string::npos) return "topic '" + topic + "' contains '//'";
    if (topic.size() == 1 || topic.back() == '/') return "topic '" + topic + "' must not end with '/'";
    if (topic == "/smx" || topic.rfind("/smx/", 0) == 0) return "topic '" + topic + "' is reserved (/smx/...)";
    return "";
}

std::string typeNameOf(const msg::MessageType* t) { return t ? t->name : "?"; }

std::vector<std::string> propertyNames(const Manifest& m)
{
    std::vector<std::string> names;
    for (const auto& p : m.properties) names.push_back(p.name);
    return names;
}

std::vector<std::string> portNames(const std::vector<PortSpec>& ports)
{
    std::vector<std::string> names;
    for (const auto& p : ports) names.push_back(p.name);
    return names;
}

std::string unknownProperty(const std::string& prop, const Manifest& m)
{
    if (m.properties.empty()) return "unknown property '" + prop + "' (" + m.type + " has no properties)";
    return "unknown property '" + prop + "' of " + m.type + " (declared: " + join(propertyNames(m)) + ")";
}

RestartPolicy parseRestart(const std::string& s, bool& ok)
{
    ok = true;
    if (s == "never") return RestartPolicy::Never;
    if (s == "on-failure") return RestartPolicy::OnFailure;
    if (s == "always") return RestartPolicy::Always;
    ok = false;
    return RestartPolicy::Never;
}

struct TopicUse
{
    const msg::MessageType* type;
    std::string user;  // "<component>.<port>"
    SourceLocation location;
};

// One `key: value` of a map. Errors about a missing (null) value point at its key.
struct Entry
{
    YAML::Node key;
    YAML::Node value;
    const YAML::Node& at() const { return value.IsNull() ? key : value; }
};

using EntryFn = std::function<void(const std::string& name, const Entry& entry)>;

class Loader
{
  public:
    Loader(const TypeCatalog& catalog, Scenario& s) : catalog_(catalog), s_(s) {}

    void loadTop(const std::string& path);
    void applyOverride(const std::string& entry);
    void checkRequired() const;
    // `hosts:`, once every component is known: agent names and process groups that exist.
    void checkHosts();
    // `end_when_done:`, once every component is known: the components exist.
    void checkEndWhenDone();

  private:
    std::optional<Entry> hosts_;
    std::optional<Entry> endWhenDone_;
    [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& message) const
    {
        throw ConfigError(locate(file_, n.Mark()), key, message);
    }
    void forEachEntry(const YAML::Node& map, const std::string& prefix, const EntryFn& fn) const;
    std::string scalar(const YAML::Node& n, const YAML::Node& at, const std::string& key,
                       const std::string& what) const;
    std::string scalar(const Entry& e, const std::string& key, const std::string& what) const
    {
        return scalar(e.value, e.at(), key, what);
    }

    void loadFile(const std::string& display, const std::string& canonical);
    YAML::Node parseFile(const std::string& display) const;
    void loadRoot(const YAML::Node& root, bool top);
    void loadTopEntry(const std::string& key, const Entry& entry, bool top);
    void loadIncludes(const Entry& entry);
    void includeOne(const YAML::Node& n, const YAML::Node& at, const std::string& key);
    void loadComponents(const Entry& entry);
    void loadComponent(const YAML::Node& node, const std::string& key);
    void setIdentity(ComponentConfig& c, const YAML::Node& node, const std::string& key,
                     const std::map<std::string, Entry>& e);
    void setProperties(ComponentConfig& c, const Manifest& m, const YAML::Node& props, const std::string& key);
    void setPorts(ComponentConfig& c, const Manifest& m, const YAML::Node& ports, const std::string& key, bool input);
    // `qos: {port: profile}`: a reader (input) or writer (output) profile of the QoS file per port.
    void setQos(ComponentConfig& c, const Manifest& m, const YAML::Node& qos, const std::string& key);
    // A number in [min, max] (domain:, deadline:), parsed as a property value is; `hint` ends the error.
    PropertyValue number(const Entry& entry, const std::string& key, PropertyType type, double min, double max,
                         const std::string& hint) const;
    void useTopic(const std::string& topic, const PortSpec& port, const std::string& user, SourceLocation loc,
                  const std::string& key);
    ComponentConfig* findComponent(const std::string& name);

    const TypeCatalog& catalog_;
    Scenario& s_;
    std::string file_;                   // the file being read, as shown in messages
    std::vector<std::string> stack_;     // canonical paths of the files being read, outermost first
    std::vector<std::string> stackDisplay_;
    std::map<std::string, SourceLocation> names_;  // component name -> where it is defined
    std::map<std::string, TopicUse> topics_;
    std::vector<std::string> keys_;  // "components[i]" of each component, parallel to s_.components
};

void Loader::forEachEntry(const YAML::Node& map, const std::string& prefix, const EntryFn& fn) const
{
    if (map.IsNull()) return;
    if (!map.IsMap()) fail(map, prefix, "expected a map");
    std::vector<std::string> seen;
    for (const auto& kv : map) {
        const YAML::Node k = kv.first;
        if (!k.IsScalar()) fail(k, prefix, "keys must be plain names");
        std::string name = k.Scalar();
        if (std::find(seen.begin(), seen.end(), name) != seen.end()) fail(k, subKey(prefix, name), "duplicate key");
        seen.push_back(name);
        fn(name, Entry{k, kv.second});
    }
}

std::string Loader::scalar(const YAML::Node& n, const YAML::Node& at, const std::string& key,
                           const std::string& what) const
{
    if (!n.IsScalar() || n.Scalar().empty()) fail(at, key, "expected " + what);
    return n.Scalar();
}

void Loader::loadTop(const std::string& path)
{
    std::error_code ec;
    if (!fs::exists(path, ec)) throw ConfigError({path, 0, 0}, "", "file does not exist");
    if (!fs::is_regular_file(path, ec)) throw ConfigError({path, 0, 0}, "", "not a regular file");
    s_.file = path;
    loadFile(path, fs::weakly_canonical(path, ec).string());
}

YAML::Node Loader::parseFile(const std::string& display) const
{
    std::ifstream in(display);
    if (!in) throw ConfigError({display, 0, 0}, "", "cannot read file");
    std::stringstream text;
    text << in.rdbuf();
    try {
        return YAML::Load(text.str());
    } catch (const YAML::ParserException& e) {
        throw ConfigError(locate(display, e.mark), "", "YAML syntax error: " + e.msg);
    }
}

void Loader::loadFile(const std::string& display, const std::string& canonical)
{
    YAML::Node root = parseFile(display);
    std::string outer = file_;
    file_ = display;
    stack_.push_back(canonical);
    stackDisplay_.push_back(display);
    try {
        loadRoot(root, stack_.size() == 1);
    } catch (const YAML::Exception& e) {
        throw ConfigError(locate(file_, e.mark), "", e.msg);
    }
    stack_.pop_back();
    stackDisplay_.pop_back();
    file_ = outer;
}

void Loader::loadRoot(const YAML::Node& root, bool top)
{
    if (!root.IsMap()) {
        throw ConfigError(locate(file_, root.Mark()), "", "expected a map with the keys " + join(kTopKeys));
    }
    forEachEntry(root, "", [&](const std::string& key, const Entry& entry) { loadTopEntry(key, entry, top); });
    if (top && s_.name.empty()) fail(root, "scenario", "missing required key (the scenario's name)");
}

void Loader::loadTopEntry(const std::string& key, const Entry& entry, bool top)
{
    if (key == "scenario") {
        std::string name = scalar(entry, key, "the scenario's name");
        if (top) s_.name = name;
    } else if (key == "domain") {
        const int domain = static_cast<int>(std::get<int64_t>(number(entry, key, PropertyType::Int, 0, 232, "")));
        if (top || !s_.domain) s_.domain = domain;
    } else if (key == "include") {
        loadIncludes(entry);
    } else if (key == "hosts") {
        if (!top) fail(entry.key, key, "hosts: belongs in the top-level scenario, not in an included file");
        hosts_ = entry;
    } else if (key == "security") {
        if (!top) fail(entry.key, key, "security: belongs in the top-level scenario, not in an included file");
        fs::path dir(scalar(entry, key, "the directory config/security/smx-security.sh made for this scenario"));
        if (dir.is_relative()) dir = fs::path(file_).parent_path() / dir;
        s_.security = dir.lexically_normal().string();
        s_.securityAt = locate(file_, entry.value.Mark());
    } else if (key == "end_when_done") {
        // As `scenario:`: an included file's is not the including scenario's (it ends as its own file says).
        if (top) endWhenDone_ = entry;
    } else if (key == "components") {
        loadComponents(entry);
    } else {
        fail(entry.key, key, "unknown key '" + key + "' (expected one of: " + join(kTopKeys) + ")");
    }
}

void Loader::loadIncludes(const Entry& entry)
{
    if (!entry.value.IsSequence()) return includeOne(entry.value, entry.at(), "include");
    for (size_t i = 0; i < entry.value.size(); ++i) {
        includeOne(entry.value[i], entry.value[i], "include[" + std::to_string(i) + "]");
    }
}

void Loader::includeOne(const YAML::Node& n, const YAML::Node& at, const std::string& key)
{
    std::string name = scalar(n, at, key, "a file name or a list of file names");
    fs::path path(name);
    if (path.is_relative()) path = fs::path(file_).parent_path() / path;
    std::string display = path.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) fail(n, key, "included file '" + name + "' does not exist (" + display + ")");
    std::string canonical = fs::weakly_canonical(path, ec).string();
    auto it = std::find(stack_.begin(), stack_.end(), canonical);
    if (it == stack_.end()) return loadFile(display, canonical);
    if (it + 1 == stack_.end()) fail(n, key, "'" + name + "' includes itself");
    std::vector<std::string> cycle(stackDisplay_.begin() + (it - stack_.begin()), stackDisplay_.end());
    cycle.push_back(display);
    fail(n, key, "include cycle: " + join(cycle, " -> "));
}

void Loader::loadComponents(const Entry& entry)
{
    const YAML::Node& list = entry.value;
    if (list.IsNull()) return;
    if (!list.IsSequence()) fail(list, "components", "expected a list of components");
    for (size_t i = 0; i < list.size(); ++i) loadComponent(list[i], "components[" + std::to_string(i) + "]");
}

void Loader::loadComponent(const YAML::Node& node, const std::string& key)
{
    if (!node.IsMap()) fail(node, key, "expected a map with the keys " + join(kComponentKeys));
    std::map<std::string, Entry> e;
    forEachEntry(node, key, [&](const std::string& k, const Entry& entry) {
        if (std::find(kComponentKeys.begin(), kComponentKeys.end(), k) == kComponentKeys.end()) {
            fail(entry.key, subKey(key, k), "unknown key '" + k + "' (expected one of: " + join(kComponentKeys) + ")");
        }
        e.emplace(k, entry);
    });
    ComponentConfig c;
    c.location = locate(file_, node.Mark());
    setIdentity(c, node, key, e);
    const Manifest* m = catalog_.find(c.type);
    auto value = [&](const char* k) { return e.count(k) ? e.at(k).value : YAML::Node(); };
    setProperties(c, *m, value("properties"), key);
    setPorts(c, *m, value("inputs"), key, true);
    setPorts(c, *m, value("outputs"), key, false);
    setQos(c, *m, value("qos"), key);
    s_.components.push_back(std::move(c));
    keys_.push_back(key);
}

void Loader::setIdentity(ComponentConfig& c, const YAML::Node& node, const std::string& key,
                         const std::map<std::string, Entry>& e)
{
    if (!e.count("name")) fail(node, key, "missing required key 'name'");
    const Entry& name = e.at("name");
    c.name = scalar(name, key + ".name", "a component name");
    if (!isIdentifier(c.name)) fail(name.at(), key + ".name", "invalid name '" + c.name + "' (use [A-Za-z0-9_])");
    auto first = names_.find(c.name);
    if (first != names_.end()) {
        fail(name.at(), key + ".name",
             "duplicate component name '" + c.name + "' (first defined at " + where(first->second) + ")");
    }
    names_[c.name] = c.location;
    if (!e.count("type")) fail(node, key, "missing required key 'type'");
    const Entry& type = e.at("type");
    c.type = scalar(type, key + ".type", "a component type");
    if (!catalog_.find(c.type)) {
        std::vector<std::string> known = catalog_.types();
        fail(type.at(), key + ".type", "unknown component type '" + c.type + "' (known types: " +
                                           (known.empty() ? std::string("none loaded") : join(known)) + ")");
    }
    c.process = c.name;
    if (e.count("process")) {
        const Entry& process = e.at("process");
        c.process = scalar(process, key + ".process", "a process name");
        if (!isIdentifier(c.process)) fail(process.at(), key + ".process", "invalid process name (use [A-Za-z0-9_])");
    }
    if (e.count("restart")) {
        bool ok = false;
        const Entry& restart = e.at("restart");
        c.restart = parseRestart(restart.value.IsScalar() ? restart.value.Scalar() : "", ok);
        if (!ok) fail(restart.at(), key + ".restart", "expected one of never, on-failure, always");
    }
    if (e.count("deadline")) {
        c.deadline = std::get<double>(number(e.at("deadline"), key + ".deadline", PropertyType::Double, 0, 86400,
                                             " (seconds a callback may run; 0: no watchdog)"));
    }
}

PropertyValue Loader::number(const Entry& entry, const std::string& key, PropertyType type, double min, double max,
                             const std::string& hint) const
{
    PropertySpec spec;
    spec.name = key;
    spec.type = type;
    spec.min = min;
    spec.max = max;
    try {
        return parseValue(spec, entry.value);
    } catch (const PropertyError& e) {
        fail(entry.at(), key, e.what() + hint);
    }
}

void Loader::setProperties(ComponentConfig& c, const Manifest& m, const YAML::Node& props, const std::string& key)
{
    std::string prefix = key + ".properties";
    forEachEntry(props, prefix, [&](const std::string& k, const Entry& entry) {
        const PropertySpec* spec = m.findProperty(k);
        if (!spec) fail(entry.key, subKey(prefix, k), unknownProperty(k, m));
        try {
            c.properties[k] = parseValue(*spec, entry.value);
        } catch (const PropertyError& e) {
            fail(entry.at(), subKey(prefix, k), e.what());
        }
    });
    for (const PropertySpec& spec : m.properties) {
        if (!c.properties.count(spec.name) && spec.defaultValue) c.properties[spec.name] = *spec.defaultValue;
    }
}

void Loader::setPorts(ComponentConfig& c, const Manifest& m, const YAML::Node& ports, const std::string& key,
                      bool input)
{
    std::string prefix = key + (input ? ".inputs" : ".outputs");
    const std::vector<PortSpec>& declared = input ? m.inputs : m.outputs;
    std::map<std::string, std::string>& topics = input ? c.inputs : c.outputs;
    std::string kind = input ? "input" : "output";
    forEachEntry(ports, prefix, [&](const std::string& k, const Entry& entry) {
        const PortSpec* port = input ? m.findInput(k) : m.findOutput(k);
        if (!port) {
            std::string names = declared.empty() ? "none" : join(portNames(declared));
            fail(entry.key, subKey(prefix, k),
                 "unknown " + kind + " port '" + k + "' of " + m.type + " (" + kind + "s: " + names + ")");
        }
        std::string topic = scalar(entry, subKey(prefix, k), "a topic name");
        std::string problem = topicProblem(topic);
        if (!problem.empty()) fail(entry.value, subKey(prefix, k), problem);
        topics[k] = topic;
        useTopic(topic, *port, c.name + "." + k, locate(file_, entry.value.Mark()), subKey(prefix, k));
    });
    for (const PortSpec& port : declared) {
        if (topics.count(port.name)) continue;
        topics[port.name] = port.defaultTopic.empty() ? "/" + c.name + "/" + port.name : port.defaultTopic;
        useTopic(topics[port.name], port, c.name + "." + port.name, c.location, subKey(prefix, port.name));
    }
}

void Loader::setQos(ComponentConfig& c, const Manifest& m, const YAML::Node& qos, const std::string& key)
{
    const std::string prefix = key + ".qos";
    forEachEntry(qos, prefix, [&](const std::string& k, const Entry& entry) {
        const bool input = m.findInput(k) != nullptr;
        if (!input && !m.findOutput(k)) {
            std::vector<std::string> all = portNames(m.inputs);
            for (const std::string& o : portNames(m.outputs)) all.push_back(o);
            fail(entry.key, subKey(prefix, k),
                 "unknown port '" + k + "' of " + m.type + " (ports: " + (all.empty() ? "none" : join(all)) + ")");
        }
        const std::string profile = scalar(entry, subKey(prefix, k), "a QoS profile name");
        bool known = false;
        try {
            known = dds::hasProfile(profile, input);
        } catch (const std::runtime_error& e) {
            fail(entry.value, subKey(prefix, k), e.what());
        }
        if (!known) {
            fail(entry.value, subKey(prefix, k),
                 "no " + std::string(input ? "data_reader" : "data_writer") + " profile '" + profile + "' in " +
                     dds::qosFile() + " (input ports take reader profiles, e.g. smx_reader_sensor)");
        }
        c.qos[k] = profile;
    });
}

void Loader::checkHosts()
{
    if (!hosts_) return;
    const std::string saved = file_;
    file_ = s_.file;  // `hosts:` is always in the top-level file
    const std::vector<std::string> groups = s_.processes();
    forEachEntry(hosts_->value, "hosts", [&](const std::string& agent, const Entry& entry) {
        if (!isIdentifier(agent)) fail(entry.key, "hosts." + agent, "invalid agent name (use [A-Za-z0-9_])");
        if (!entry.value.IsSequence()) fail(entry.at(), "hosts." + agent, "expected a list of process groups");
        for (size_t i = 0; i < entry.value.size(); ++i) {
            const YAML::Node& g = entry.value[i];
            const std::string key = "hosts." + agent + "[" + std::to_string(i) + "]";
            if (!g.IsScalar()) fail(g, key, "expected a process group name");
            const std::string group = g.Scalar();
            if (std::find(groups.begin(), groups.end(), group) == groups.end())
                fail(g, key, "no process group '" + group + "' (groups: " + join(groups) + ")");
            auto [it, inserted] = s_.hostOf.emplace(group, agent);
            if (!inserted) fail(g, key, "process group '" + group + "' is already on host '" + it->second + "'");
        }
    });
    file_ = saved;
}

void Loader::checkEndWhenDone()
{
    if (!endWhenDone_) return;
    const std::string saved = file_;
    file_ = s_.file;  // always in the top-level file
    const YAML::Node& v = endWhenDone_->value;
    std::vector<std::string> names;
    for (const ComponentConfig& c : s_.components) names.push_back(c.name);
    auto add = [&](const YAML::Node& n, const std::string& key) {
        if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "expected a component name");
        const std::string name = n.Scalar();
        if (std::find(names.begin(), names.end(), name) == names.end())
            fail(n, key, "no component '" + name + "' (components: " + join(names) + ")");
        if (std::find(s_.endWhenDone.begin(), s_.endWhenDone.end(), name) != s_.endWhenDone.end())
            fail(n, key, "component '" + name + "' is named twice");
        s_.endWhenDone.push_back(name);
    };
    if (v.IsSequence()) {
        if (v.size() == 0) fail(endWhenDone_->at(), "end_when_done", "expected a component name or a list of them");
        for (size_t i = 0; i < v.size(); ++i) add(v[i], "end_when_done[" + std::to_string(i) + "]");
    } else {
        add(v.IsNull() ? endWhenDone_->key : v, "end_when_done");
    }
    s_.endWhenDoneAt = locate(file_, endWhenDone_->value.Mark());
    file_ = saved;
}

void Loader::useTopic(const std::string& topic, const PortSpec& port, const std::string& user, SourceLocation loc,
                      const std::string& key)
{
    auto [it, inserted] = topics_.emplace(topic, TopicUse{port.type, user, loc});
    if (inserted || it->second.type == port.type) return;
    const TopicUse& first = it->second;
    throw ConfigError(std::move(loc), key,
                      "topic " + topic + " is used with two message types: " + typeNameOf(first.type) + " by " +
                          first.user + " (" + where(first.location) + ") and " + typeNameOf(port.type) + " by " +
                          user);
}

ComponentConfig* Loader::findComponent(const std::string& name)
{
    for (auto& c : s_.components) {
        if (c.name == name) return &c;
    }
    return nullptr;
}

void Loader::applyOverride(const std::string& entry)
{
    SourceLocation loc{"command line", 0, 0};
    std::string key = "--set " + entry;
    size_t eq = entry.find('=');
    size_t dot = entry.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq) {
        throw ConfigError(loc, key, "expected <component>.<property>=<value>");
    }
    std::string name = entry.substr(0, dot);
    std::string prop = entry.substr(dot + 1, eq - dot - 1);
    ComponentConfig* c = findComponent(name);
    if (!c) {
        std::vector<std::string> names;
        for (const auto& other : s_.components) names.push_back(other.name);
        throw ConfigError(loc, key, "unknown component '" + name + "' (components: " + join(names) + ")");
    }
    const Manifest* m = catalog_.find(c->type);
    const PropertySpec* spec = m->findProperty(prop);
    if (!spec) throw ConfigError(loc, key, unknownProperty(prop, *m));
    try {
        c->properties[prop] = parseValue(*spec, entry.substr(eq + 1));
    } catch (const PropertyError& e) {
        throw ConfigError(loc, key, e.what());
    }
}

void Loader::checkRequired() const
{
    for (size_t i = 0; i < s_.components.size(); ++i) {
        const ComponentConfig& c = s_.components[i];
        const Manifest* m = catalog_.find(c.type);
        for (const PropertySpec& spec : m->properties) {
            if (c.properties.count(spec.name)) continue;
            std::string what = typeName(spec.type) + (spec.unit.empty() ? "" : ", " + spec.unit);
            throw ConfigError(c.location, keys_[i] + ".properties." + spec.name,
                              "missing required property '" + spec.name + "' (" + what + ") of " + c.type +
                                  "; set it here or with --set " + c.name + "." + spec.name + "=<value>");
        }
    }
}

}  // namespace

ConfigError::ConfigError(SourceLocation loc, std::string key, std::string message)
    : std::runtime_error(formatError(loc, key, message)),
      loc_(std::move(loc)),
      key_(std::move(key)),
      message_(std::move(message))
{
}

std::string toString(RestartPolicy p)
{
    switch (p) {
        case RestartPolicy::Never: return "never";
        case RestartPolicy::OnFailure: return "on-failure";
        case RestartPolicy::Always: return "always";
    }
    return "never";
}

std::vector<std::string> Scenario::processes() const
{
    std::vector<std::string> out;
    for (const auto& c : components) {
        if (std::find(out.begin(), out.end(), c.process) == out.end()) out.push_back(c.process);
    }
    return out;
}

std::vector<const ComponentConfig*> Scenario::componentsIn(const std::string& process) const
{
    std::vector<const ComponentConfig*> out;
    for (const auto& c : components) {
        if (c.process == process) out.push_back(&c);
    }
    return out;
}

const ComponentConfig* Scenario::find(const std::string& component) const
{
    for (const auto& c : components) {
        if (c.name == component) return &c;
    }
    return nullptr;
}

Scenario loadScenario(const std::string& path, const TypeCatalog& catalog, const std::vector<std::string>& overrides)
{
    Scenario s;
    Loader loader(catalog, s);
    loader.loadTop(path);
    for (const auto& entry : overrides) loader.applyOverride(entry);
    loader.checkRequired();
    loader.checkHosts();
    loader.checkEndWhenDone();
    return s;
}

}  // namespace smx
