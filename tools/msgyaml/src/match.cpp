// Predicates on values: equality (numbers numerically), order, membership, substring, regex.
#include "numbers.h"

#include <smx/msg_yaml.h>

#include <fmt/format.h>

#include <cmath>
#include <regex>

namespace smx::msgyaml {

namespace {

const char* const kOperators = "eq, ne, lt, le, gt, ge, in, contains, matches";

std::string shown(const YAML::Node& n)
{
    if (!n.IsDefined() || n.IsNull()) return "~";
    if (n.IsScalar()) return n.Scalar().empty() ? "''" : n.Scalar();
    YAML::Emitter e;
    e << YAML::Flow << n;
    std::string s = e.c_str();
    if (s.size() > 120) s = s.substr(0, 117) + "...";
    return s;
}

std::string lineOf(const YAML::Node& n)
{
    return n.Mark().line >= 0 ? fmt::format("line {}: ", n.Mark().line + 1) : "";
}

bool scalarEqual(const std::string& a, const std::string& b)
{
    long double x, y;
    if (detail::parseReal(a, x) && detail::parseReal(b, y)) return (std::isnan(x) && std::isnan(y)) || x == y;
    bool p, q;
    if (detail::parseBool(a, p) && detail::parseBool(b, q)) return p == q;
    return a == b;
}

bool isNothing(const YAML::Node& n)
{
    return !n.IsDefined() || n.IsNull();
}

bool equal(const YAML::Node& a, const YAML::Node& b)
{
    if (isNothing(b)) return isNothing(a) || (a.IsScalar() && a.Scalar().empty());
    if (isNothing(a)) return b.IsScalar() && b.Scalar().empty();
    if (a.Type() != b.Type()) return false;
    if (a.IsScalar()) return scalarEqual(a.Scalar(), b.Scalar());
    if (a.size() != b.size()) return false;
    if (a.IsSequence()) {
        for (size_t i = 0; i < a.size(); ++i)
            if (!equal(a[i], b[i])) return false;
        return true;
    }
    for (const auto& kv : a) {
        const YAML::Node other = b[kv.first.Scalar()];
        if (!other.IsDefined() || !equal(kv.second, other)) return false;
    }
    return true;
}

// Numbers numerically; two texts that are not numbers in string order; else no order.
bool ordered(const YAML::Node& value, const YAML::Node& arg, const std::string& op)
{
    if (!value.IsScalar()) return false;
    long double x, y;
    const bool nx = detail::parseReal(value.Scalar(), x), ny = detail::parseReal(arg.Scalar(), y);
    int c;
    if (nx && ny) {
        if (std::isnan(x) || std::isnan(y)) return false;
        c = x < y ? -1 : (x > y ? 1 : 0);
    } else if (!nx && !ny) {
        c = value.Scalar().compare(arg.Scalar());
    } else {
        return false;
    }
    if (op == "lt") return c < 0;
    if (op == "le") return c <= 0;
    if (op == "gt") return c > 0;
    return c >= 0;
}

bool contains(const YAML::Node& value, const YAML::Node& arg)
{
    if (value.IsScalar()) return arg.IsScalar() && value.Scalar().find(arg.Scalar()) != std::string::npos;
    if (value.IsSequence()) {
        for (const YAML::Node& e : value)
            if (equal(e, arg)) return true;
        return false;
    }
    if (value.IsMap()) return arg.IsScalar() && value[arg.Scalar()].IsDefined();
    return false;
}

// The operator's argument has the kind it needs; the regex compiles.
void check(const std::string& op, const YAML::Node& key, const YAML::Node& arg, const std::string& path)
{
    const std::string at = lineOf(key) + path + ": ";
    if (op == "eq" || op == "ne" || op == "contains") return;
    if (op == "in") {
        if (!arg.IsSequence()) throw CodecError(at + "'in' takes a list, e.g. in: [1, 2]");
        return;
    }
    if (op == "lt" || op == "le" || op == "gt" || op == "ge" || op == "matches") {
        if (!arg.IsScalar()) throw CodecError(fmt::format("{}'{}' takes a scalar, got {}", at, op, shown(arg)));
        if (op == "matches") {
            try {
                std::regex re(arg.Scalar(), std::regex::ECMAScript);
            } catch (const std::regex_error& e) {
                throw CodecError(
                    fmt::format("{}'matches': bad regular expression '{}': {}", at, arg.Scalar(), e.what()));
            }
        }
        return;
    }
    throw CodecError(fmt::format("{}unknown operator '{}' (operators: {})", at, op, kOperators));
}

bool holds(const std::string& op, const YAML::Node& value, const YAML::Node& arg)
{
    if (op == "eq") return equal(value, arg);
    if (op == "ne") return !equal(value, arg);
    if (op == "in") {
        for (const YAML::Node& e : arg)
            if (equal(value, e)) return true;
        return false;
    }
    if (op == "contains") return contains(value, arg);
    if (op == "matches")
        return value.IsScalar() && std::regex_search(value.Scalar(), std::regex(arg.Scalar(), std::regex::ECMAScript));
    return ordered(value, arg, op);
}

} // namespace

bool matches(const YAML::Node& value, const YAML::Node& condition, const std::string& path, std::string* why)
{
    if (!condition.IsMap()) {
        if (equal(value, condition)) return true;
        if (why) *why = fmt::format("{} = {}, expected {}", path, shown(value), shown(condition));
        return false;
    }
    for (const auto& kv : condition) {
        const std::string op = kv.first.IsScalar() ? kv.first.Scalar() : shown(kv.first);
        check(op, kv.first, kv.second, path);
    }
    for (const auto& kv : condition) {
        const std::string op = kv.first.Scalar();
        if (holds(op, value, kv.second)) continue;
        if (why) *why = fmt::format("{} = {}, expected {} {}", path, shown(value), op, shown(kv.second));
        return false;
    }
    return true;
}

} // namespace smx::msgyaml
