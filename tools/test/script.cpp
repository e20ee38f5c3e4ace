#include "script.h"

#include "steps.h"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace smx::test {
namespace {

std::string place(const std::string& file, const YAML::Mark& mark)
{
    std::string out = file;
    if (mark.line >= 0) out += fmt::format(":{}:{}", mark.line + 1, mark.column + 1);
    return out;
}

std::string join(const std::vector<std::string>& v)
{
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
}

}  // namespace

ScriptError::ScriptError(const std::string& file, const YAML::Mark& mark, const std::string& key,
                         const std::string& message)
    : std::runtime_error(place(file, mark) + ": " + (key.empty() ? "" : key + ": ") + message)
{
}

bool Vars::hasResultRef(const std::string& text)
{
    for (size_t p = text.find("${"); p != std::string::npos; p = text.find("${", p + 2)) {
        const size_t e = text.find('}', p);
        if (e == std::string::npos) return false;
        const std::string ref = text.substr(p + 2, e - p - 2);
        if (ref.find('.') != std::string::npos && ref.rfind("env:", 0) != 0) return true;
    }
    return false;
}

std::string Vars::expand(const std::string& text, bool running) const
{
    std::string out;
    size_t i = 0;
    while (i < text.size()) {
        const size_t p = text.find("${", i);
        if (p == std::string::npos) {
            out += text.substr(i);
            break;
        }
        out += text.substr(i, p - i);
        const size_t e = text.find('}', p);
        if (e == std::string::npos) throw std::runtime_error("'${' without '}'");
        const std::string ref = text.substr(p + 2, e - p - 2);
        i = e + 1;
        if (ref.rfind("env:", 0) == 0) {
            const char* v = std::getenv(ref.substr(4).c_str());
            if (!v) throw std::runtime_error(fmt::format("${{{}}}: environment variable {} is not set", ref, ref.substr(4)));
            out += v;
            continue;
        }
        if (auto it = fixed.find(ref); it != fixed.end()) {
            out += it->second;
            continue;
        }
        if (ref == "domain" && !running) { // known once the script is read
            out += "${domain}";
            continue;
        }
        const size_t dot = ref.find('.');
        if (dot == std::string::npos) {
            std::vector<std::string> known;
            for (const auto& [k, v] : fixed) known.push_back(k);
            throw std::runtime_error(fmt::format("unknown substitution ${{{}}} (known: {}, env:NAME, <as>.<key>)", ref,
                                                 join(known)));
        }
        const std::string name = ref.substr(0, dot), key = ref.substr(dot + 1);
        if (!running) {
            if (!declared.count(name)) {
                throw std::runtime_error(fmt::format("${{{}}}: no earlier step has `as: {}`", ref, name));
            }
            out += "${" + ref + "}";
            continue;
        }
        auto r = results.find(name);
        if (r == results.end()) throw std::runtime_error(fmt::format("${{{}}}: step '{}' has no results", ref, name));
        auto v = r->second.find(key);
        if (v == r->second.end()) {
            std::vector<std::string> keys;
            for (const auto& [k, x] : r->second) keys.push_back(k);
            throw std::runtime_error(fmt::format("${{{}}}: '{}' has no '{}' (it has: {})", ref, name, key, join(keys)));
        }
        out += v->second;
    }
    return out;
}

Opts::Opts(YAML::Node node, std::string key, const std::string& file, const std::string& dir, const Vars& vars,
           bool running)
    : node_(std::move(node)), key_(std::move(key)), file_(file), dir_(dir), vars_(vars), running_(running)
{
}

bool Opts::has(const std::string& name) const { return node_.IsMap() && node_[name].IsDefined() && !node_[name].IsNull(); }

void Opts::fail(const std::string& name, const std::string& message) const
{
    const YAML::Node n = node_.IsMap() && node_[name] ? node_[name] : node_;
    throw ScriptError(file_, n.Mark(), key(name), message);
}

void Opts::failAt(const YAML::Node& n, const std::string& k, const std::string& message) const
{
    throw ScriptError(file_, n.Mark(), k, message);
}

std::string Opts::expand(const std::string& text, const YAML::Node& where, const std::string& k) const
{
    try {
        return vars_.expand(text, running_);
    } catch (const std::runtime_error& e) {
        throw ScriptError(file_, where.Mark(), k, e.what());
    }
}

std::string Opts::str(const std::string& name, const std::string& fallback) const
{
    if (!has(name)) return fallback;
    const YAML::Node n = node_[name];
    if (!n.IsScalar()) fail(name, "expected a scalar");
    return expand(n.Scalar(), n, key(name));
}

std::string Opts::requiredStr(const std::string& name) const
{
    if (!has(name)) throw ScriptError(file_, node_.Mark(), key_, "missing `" + name + "`");
    return str(name);
}

std::optional<double> Opts::optNum(const std::string& name) const
{
    if (!has(name)) return std::nullopt;
    const std::string s = str(name);
    if (!running_ && Vars::hasResultRef(s)) return std::nullopt;
    try {
        size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size()) return v;
    } catch (const std::exception&) {
    }
    fail(name, "expected a number, not '" + s + "'");
}

double Opts::num(const std::string& name, double fallback) const
{
    const auto v = optNum(name);
    return v ? *v : fallback;
}

bool Opts::flag(const std::string& name, bool fallback) const
{
    if (!has(name)) return fallback;
    const std::string s = str(name);
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail(name, "expected true or false, not '" + s + "'");
}

std::vector<std::string> Opts::strings(const std::string& name) const
{
    std::vector<std::string> out;
    if (!has(name)) return out;
    const YAML::Node n = node_[name];
    if (n.IsScalar()) return {str(name)};
    if (!n.IsSequence()) fail(name, "expected a list");
    for (size_t i = 0; i < n.size(); ++i) {
        if (!n[i].IsScalar()) failAt(n[i], fmt::format("{}[{}]", key(name), i), "expected a scalar");
        out.push_back(expand(n[i].Scalar(), n[i], fmt::format("{}[{}]", key(name), i)));
    }
    return out;
}

std::string Opts::resolvePath(const std::string& p) const
{
    if (p.empty() || fs::path(p).is_absolute()) return p;
    return (fs::path(dir_) / p).lexically_normal().string();
}

std::string Opts::path(const std::string& name) const { return resolvePath(str(name)); }

YAML::Node Opts::expandTree(const YAML::Node& n) const
{
    if (n.IsScalar()) {
        YAML::Node out(expand(n.Scalar(), n, key_));
        if (n.Tag() == "!") out.SetTag("!"); // a quoted scalar stays a string
        return out;
    }
    if (n.IsSequence()) {
        YAML::Node out(YAML::NodeType::Sequence);
        for (const YAML::Node& e : n) out.push_back(expandTree(e));
        return out;
    }
    if (n.IsMap()) {
        YAML::Node out(YAML::NodeType::Map);
        for (const auto& kv : n) out[kv.first.Scalar()] = expandTree(kv.second);
        return out;
    }
    return YAML::Clone(n);
}

YAML::Node Opts::tree(const std::string& name) const
{
    if (!has(name)) return YAML::Node();
    return expandTree(node_[name]);
}

// ---------------------------------------------------------------------------------------------

namespace {

const std::vector<std::string> kTopKeys = {"name", "timeout", "domain", "steps"};

Step readStep(const std::string& file, const std::string& dir, const YAML::Node& n, int index, Vars& vars)
{
    const std::string key = fmt::format("steps[{}]", index - 1);
    if (!n.IsMap() || n.size() != 1) {
        throw ScriptError(file, n.Mark(), key,
                          "expected a map with one step key (" + join(stepKindNames()) + ") and its options");
    }
    const std::string kind = n.begin()->first.as<std::string>();
    const StepKind* k = findStepKind(kind);
    if (!k) {
        throw ScriptError(file, n.begin()->first.Mark(), key,
                          fmt::format("unknown step '{}' (steps: {})", kind, join(stepKindNames())));
    }
    Step s;
    s.index = index;
    s.kind = kind;
    s.key = key + "." + kind;
    s.options = n.begin()->second;
    s.mark = n.Mark();
    if (s.options.IsScalar() && kind == "stop") {
        YAML::Node m(YAML::NodeType::Map);
        m["name"] = s.options;
        s.options = m;
    }
    if (!s.options.IsMap()) throw ScriptError(file, s.options.Mark(), s.key, "expected a map of options");
    std::vector<std::string> allowed = k->keys;
    allowed.push_back("timeout");
    allowed.push_back("as");
    for (const auto& o : s.options) {
        const std::string name = o.first.as<std::string>();
        if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
            throw ScriptError(file, o.first.Mark(), s.key + "." + name,
                              fmt::format("unknown option (options of {}: {})", kind, join(allowed)));
        }
    }
    const Opts opts(s.options, s.key, file, dir, vars, false);
    if (opts.optNum("timeout") && *opts.optNum("timeout") <= 0) opts.fail("timeout", "must be positive");
    k->check(opts, vars);
    if (opts.has("as")) vars.declared.insert(opts.str("as"));
    return s;
}

}  // namespace

Script loadScript(const std::string& file, Vars& vars)
{
    Script s;
    s.file = file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw ScriptError(file, YAML::Mark::null_mark(), "", "no such file");
    s.dir = fs::absolute(fs::path(file).parent_path(), ec).lexically_normal().string();
    vars.fixed["script_dir"] = s.dir;
    YAML::Node root;
    try {
        root = YAML::LoadFile(file);
    } catch (const YAML::ParserException& e) {
        throw ScriptError(file, e.mark, "", "YAML syntax error: " + e.msg);
    } catch (const YAML::Exception& e) {
        throw ScriptError(file, e.mark, "", e.msg);
    }
    if (!root.IsMap()) throw ScriptError(file, root.Mark(), "", "expected a map with the keys " + join(kTopKeys));
    for (const auto& kv : root) {
        const std::string k = kv.first.as<std::string>();
        if (std::find(kTopKeys.begin(), kTopKeys.end(), k) == kTopKeys.end()) {
            throw ScriptError(file, kv.first.Mark(), k, "unknown key (keys: " + join(kTopKeys) + ")");
        }
    }
    const Opts top(root, "", file, s.dir, vars, false);
    auto topKey = [](const std::string& k) { return k; };
    try {
        s.name = root["name"] ? root["name"].as<std::string>() : fs::path(file).stem().string();
        if (root["timeout"]) {
            s.timeout = root["timeout"].as<double>();
            if (s.timeout <= 0) throw ScriptError(file, root["timeout"].Mark(), topKey("timeout"), "must be positive");
        }
        if (root["domain"]) {
            s.domain = root["domain"].as<int>();
            if (*s.domain < 0 || *s.domain > 232) {
                throw ScriptError(file, root["domain"].Mark(), "domain", "expected a DDS domain id in [0, 232]");
            }
        }
    } catch (const YAML::BadConversion& e) {
        throw ScriptError(file, e.mark, "", "wrong type: " + e.msg);
    }
    const YAML::Node steps = root["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0) {
        throw ScriptError(file, steps ? steps.Mark() : root.Mark(), "steps", "expected a list of steps");
    }
    for (size_t i = 0; i < steps.size(); ++i) s.steps.push_back(readStep(file, s.dir, steps[i], int(i) + 1, vars));
    return s;
}

}  // namespace smx::test
