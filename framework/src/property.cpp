#include <smx/property.h>

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <regex>

namespace smx {

namespace {

PropertyType elementType(PropertyType t)
{
    switch (t) {
        case PropertyType::IntList: return PropertyType::Int;
        case PropertyType::DoubleList: return PropertyType::Double;
        case PropertyType::StringList: return PropertyType::String;
        default: return t;
    }
}

// The shortest text that reads back as the same double.
std::string formatDouble(double d)
{
    if (std::isnan(d)) return ".nan";
    if (std::isinf(d)) return d > 0 ? ".inf" : "-.inf";
    if (d == std::floor(d) && std::fabs(d) < 1e15) return std::to_string(static_cast<long long>(d));
    char buf[32];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, d);
        if (std::strtod(buf, nullptr) == d) break;
    }
    return buf;
}

bool isBoolText(const std::string& s, bool* value = nullptr)
{
    static const char* const trues[] = {"true", "True", "TRUE"};
    static const char* const falses[] = {"false", "False", "FALSE"};
    for (const char* t : trues) {
        if (s == t) return value ? (*value = true, true) : true;
    }
    for (const char* f : falses) {
        if (s == f) return value ? (*value = false, true) : true;
    }
    return false;
}

bool isNullText(const std::string& s) { return s.empty() || s == "~" || s == "null" || s == "Null" || s == "NULL"; }

bool parseIntText(const std::string& s, int64_t& out)
{
    static const std::regex dec("[-+]?[0-9]+");
    static const std::regex hex("0x[0-9a-fA-F]+");
    bool isHex = std::regex_match(s, hex);
    if (!isHex && !std::regex_match(s, dec)) return false;
    errno = 0;
    char* end = nullptr;
    long long v = isHex ? std::strtoll(s.c_str() + 2, &end, 16) : std::strtoll(s.c_str(), &end, 10);
    if (errno == ERANGE) return false;
    out = v;
    return true;
}

bool parseDoubleText(const std::string& s, double& out)
{
    static const std::regex num("[-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?");
    static const std::regex inf("[-+]?\\.(inf|Inf|INF)");
    static const std::regex nan("\\.(nan|NaN|NAN)");
    int64_t i = 0;
    if (parseIntText(s, i)) {
        out = static_cast<double>(i);
    } else if (std::regex_match(s, num)) {
        out = std::strtod(s.c_str(), nullptr);
    } else if (std::regex_match(s, inf)) {
        out = s[0] == '-' ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
    } else if (std::regex_match(s, nan)) {
        out = std::numeric_limits<double>::quiet_NaN();
    } else {
        return false;
    }
    return true;
}

// Whether a plain (unquoted) YAML scalar would read back as this string.
bool isPlainSafe(const std::string& s)
{
    static const std::regex safe("[A-Za-z_/.][A-Za-z0-9_/.+-]*");
    double d = 0;
    return std::regex_match(s, safe) && !isBoolText(s) && !isNullText(s) && !parseDoubleText(s, d);
}

std::string quote(const std::string& s)
{
    if (isPlainSafe(s)) return s;
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
            case '"': out += "\\\""; break;
            case '\\': out += "\\\\"; break;
            case '\n': out += "\\n"; break;
            case '\t': out += "\\t"; break;
            default: out += c;
        }
    }
    return out + "\"";
}

template <class T, class F>
std::string formatList(const std::vector<T>& v, F&& format)
{
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + format(v[i]);
    return out + "]";
}

// How a node looks in an error message.
std::string describeNode(const YAML::Node& node)
{
    switch (node.Type()) {
        case YAML::NodeType::Null: return "null";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Map: return "a map";
        case YAML::NodeType::Scalar:
            if (node.Tag() == "!" || node.Tag() == "tag:yaml.org,2002:str") return "string '" + node.Scalar() + "'";
            return "'" + node.Scalar() + "'";
        default: return "nothing";
    }
}

[[noreturn]] void expected(PropertyType t, const YAML::Node& node)
{
    throw PropertyError("expected " + typeName(t) + ", got " + describeNode(node));
}

// A scalar written without quotes or an explicit tag: only those can be numbers or booleans.
bool isPlainScalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "?"; }

PropertyValue parseScalar(PropertyType t, const YAML::Node& node)
{
    const std::string& text = node.IsScalar() ? node.Scalar() : std::string();
    switch (t) {
        case PropertyType::Bool: {
            bool b = false;
            if (!isPlainScalar(node) || !isBoolText(text, &b)) expected(t, node);
            return b;
        }
        case PropertyType::Int: {
            int64_t i = 0;
            if (!isPlainScalar(node) || !parseIntText(text, i)) expected(t, node);
            return i;
        }
        case PropertyType::Double: {
            double d = 0;
            if (!isPlainScalar(node) || !parseDoubleText(text, d)) expected(t, node);
            return d;
        }
        default:
            if (!node.IsScalar()) expected(t, node);
            return text;
    }
}

template <class T>
std::vector<T> parseList(PropertyType list, const YAML::Node& node)
{
    if (!node.IsSequence()) expected(list, node);
    std::vector<T> out;
    for (size_t i = 0; i < node.size(); ++i) {
        try {
            out.push_back(std::get<T>(parseScalar(elementType(list), node[i])));
        } catch (const PropertyError& e) {
            throw PropertyError("element " + std::to_string(i) + ": " + e.what());
        }
    }
    return out;
}

std::string withUnit(const std::string& text, const PropertySpec& spec)
{
    return spec.unit.empty() ? text : text + " " + spec.unit;
}

void checkRange(const PropertySpec& spec, double v, const std::string& text)
{
    bool low = spec.min && !(v >= *spec.min);
    bool high = spec.max && !(v <= *spec.max);
    if (!low && !high) return;
    if (spec.min && spec.max) {
        throw PropertyError(withUnit("value " + text + " is out of range [" + formatDouble(*spec.min) + ", " +
                                         formatDouble(*spec.max) + "]",
                                     spec));
    }
    if (low) throw PropertyError(withUnit("value " + text + " is below the minimum " + formatDouble(*spec.min), spec));
    throw PropertyError(withUnit("value " + text + " is above the maximum " + formatDouble(*spec.max), spec));
}

template <class T>
void checkElements(const PropertySpec& spec, const std::vector<T>& v)
{
    for (size_t i = 0; i < v.size(); ++i) {
        try {
            checkRange(spec, static_cast<double>(v[i]), formatValue(PropertyValue(v[i])));
        } catch (const PropertyError& e) {
            throw PropertyError("element " + std::to_string(i) + ": " + e.what());
        }
    }
}

std::string joinChoices(const std::vector<std::string>& choices)
{
    std::string out;
    for (const auto& c : choices) out += (out.empty() ? "" : ", ") + c;
    return out;
}

size_t variantIndexFor(PropertyType t)
{
    switch (t) {
        case PropertyType::Bool: return 0;
        case PropertyType::Int: return 1;
        case PropertyType::Double: return 2;
        case PropertyType::String:
        case PropertyType::Enum: return 3;
        case PropertyType::IntList: return 4;
        case PropertyType::DoubleList: return 5;
        case PropertyType::StringList: return 6;
    }
    return 3;
}

const char* variantTypeName(size_t index)
{
    static const char* const names[] = {"bool", "int", "double", "string", "list of int", "list of double",
                                        "list of string"};
    return index < 7 ? names[index] : "?";
}

}  // namespace

std::string typeName(PropertyType t)
{
    switch (t) {
        case PropertyType::Bool: return "bool";
        case PropertyType::Int: return "int";
        case PropertyType::Double: return "double";
        case PropertyType::String: return "string";
        case PropertyType::Enum: return "enum";
        case PropertyType::IntList: return "list of int";
        case PropertyType::DoubleList: return "list of double";
        case PropertyType::StringList: return "list of string";
    }
    return "?";
}

std::string formatValue(const PropertyValue& v)
{
    struct Formatter
    {
        std::string operator()(bool b) const { return b ? "true" : "false"; }
        std::string operator()(int64_t i) const { return std::to_string(i); }
        std::string operator()(double d) const { return formatDouble(d); }
        std::string operator()(const std::string& s) const { return quote(s); }
        std::string operator()(const std::vector<int64_t>& l) const { return formatList(l, *this); }
        std::string operator()(const std::vector<double>& l) const { return formatList(l, *this); }
        std::string operator()(const std::vector<std::string>& l) const { return formatList(l, *this); }
    };
    return std::visit(Formatter{}, v);
}

void validate(const PropertySpec& spec, const PropertyValue& v)
{
    if (v.index() != variantIndexFor(spec.type)) {
        throw PropertyError("expected " + typeName(spec.type) + ", got " + variantTypeName(v.index()) + " " +
                            formatValue(v));
    }
    if (auto* i = std::get_if<int64_t>(&v)) checkRange(spec, static_cast<double>(*i), formatValue(v));
    if (auto* d = std::get_if<double>(&v)) checkRange(spec, *d, formatValue(v));
    if (auto* l = std::get_if<std::vector<int64_t>>(&v)) checkElements(spec, *l);
    if (auto* l = std::get_if<std::vector<double>>(&v)) checkElements(spec, *l);
    if (spec.type == PropertyType::Enum) {
        const auto& s = std::get<std::string>(v);
        for (const auto& c : spec.choices) {
            if (c == s) return;
        }
        throw PropertyError("expected one of " + joinChoices(spec.choices) + ", got '" + s + "'");
    }
}

PropertyValue parseValue(const PropertySpec& spec, const YAML::Node& node)
{
    PropertyValue v;
    switch (spec.type) {
        case PropertyType::IntList: v = parseList<int64_t>(spec.type, node); break;
        case PropertyType::DoubleList: v = parseList<double>(spec.type, node); break;
        case PropertyType::StringList: v = parseList<std::string>(spec.type, node); break;
        default: v = parseScalar(spec.type, node);
    }
    validate(spec, v);
    return v;
}

PropertyValue parseValue(const PropertySpec& spec, const std::string& text)
{
    YAML::Node node;
    try {
        node = YAML::Load(text);
    } catch (const YAML::Exception& e) {
        if (spec.type != PropertyType::String) throw PropertyError("invalid value '" + text + "': " + e.msg);
    }
    // On the command line a string property takes the text as it is unless it is a YAML scalar.
    if (spec.type == PropertyType::String && !node.IsScalar()) node = YAML::Node(text);
    return parseValue(spec, node);
}

}  // namespace smx
