#include <smx/manifest.h>

#include <algorithm>
#include <cctype>
#include <sstream>

namespace smx {

namespace {

template <class T>
const T* findByName(const std::vector<T>& items, const std::string& name)
{
    for (const T& item : items) {
        if (item.name == name) return &item;
    }
    return nullptr;
}

std::string typeNameOf(const PortSpec& p) { return p.type ? p.type->name : "?"; }

std::string lowercaseName(const std::string& type)
{
    std::string out;
    for (char c : type) {
        bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '_';
        out += ok ? static_cast<char>(std::tolower(static_cast<unsigned char>(c))) : '_';
    }
    return out.empty() ? "component" : out;
}

std::string formatBound(double d) { return formatValue(PropertyValue(d)); }

std::string rangeText(const PropertySpec& p)
{
    if (p.min && p.max) return "[" + formatBound(*p.min) + ", " + formatBound(*p.max) + "]";
    if (p.min) return ">= " + formatBound(*p.min);
    if (p.max) return "<= " + formatBound(*p.max);
    return "";
}

std::string joinNonEmpty(const std::vector<std::string>& parts, const std::string& sep)
{
    std::string out;
    for (const auto& part : parts) {
        if (part.empty()) continue;
        out += (out.empty() ? "" : sep) + part;
    }
    return out;
}

void describePorts(std::ostringstream& out, const char* title, const std::vector<PortSpec>& ports)
{
    out << title << ":";
    if (ports.empty()) out << " none";
    out << "\n";
    for (const PortSpec& p : ports) {
        std::vector<std::string> parts{typeNameOf(p)};
        if (p.input) parts.push_back(p.required ? "required" : "optional");
        if (!p.defaultTopic.empty()) parts.push_back("default topic " + p.defaultTopic);
        out << "  " << p.name << " (" << joinNonEmpty(parts, ", ") << ")";
        if (!p.description.empty()) out << ": " << p.description;
        out << "\n";
    }
}

void describeProperties(std::ostringstream& out, const std::vector<PropertySpec>& props)
{
    out << "Properties:";
    if (props.empty()) out << " none";
    out << "\n";
    for (const PropertySpec& p : props) {
        std::vector<std::string> parts{typeName(p.type)};
        parts.push_back(p.required() ? "required" : "default " + formatValue(*p.defaultValue));
        if (!p.unit.empty()) parts.push_back("unit " + p.unit);
        if (p.min || p.max) parts.push_back("range " + rangeText(p));
        if (!p.choices.empty()) parts.push_back("choices " + joinNonEmpty(p.choices, "|"));
        if (p.dynamic) parts.push_back("dynamic");
        out << "  " << p.name << " (" << joinNonEmpty(parts, ", ") << ")";
        if (!p.description.empty()) out << ": " << p.description;
        out << "\n";
    }
}

void snippetPorts(std::ostringstream& out, const char* key, const std::string& component,
                  const std::vector<PortSpec>& ports)
{
    if (ports.empty()) return;
    out << "  " << key << ":\n";
    for (const PortSpec& p : ports) {
        std::string topic = p.defaultTopic.empty() ? "/" + component + "/" + p.name : p.defaultTopic;
        out << "    " << p.name << ": " << topic << "\n";
    }
}

void snippet(std::ostringstream& out, const Manifest& m)
{
    std::string name = lowercaseName(m.type);
    out << "- name: " << name << "\n";
    out << "  type: " << m.type << "\n";
    if (!m.properties.empty()) out << "  properties:\n";
    for (const PropertySpec& p : m.properties) {
        std::string value = p.required() ? "~" : formatValue(*p.defaultValue);
        std::string required = p.required() ? "required " + typeName(p.type) : "";
        std::string comment = joinNonEmpty({required, p.unit, p.description}, ", ");
        out << "    " << p.name << ": " << value;
        if (!comment.empty()) out << "  # " << comment;
        out << "\n";
    }
    snippetPorts(out, "inputs", name, m.inputs);
    snippetPorts(out, "outputs", name, m.outputs);
}

}  // namespace

const PortSpec* Manifest::findInput(const std::string& name) const { return findByName(inputs, name); }

const PortSpec* Manifest::findOutput(const std::string& name) const { return findByName(outputs, name); }

const PortSpec* Manifest::findPort(const std::string& name) const
{
    const PortSpec* p = findInput(name);
    return p ? p : findOutput(name);
}

const PropertySpec* Manifest::findProperty(const std::string& name) const { return findByName(properties, name); }

PortBuilder ManifestBuilder::addPort(std::vector<PortSpec>& ports, std::string name, const msg::MessageType* type,
                                     bool input)
{
    if (name.empty()) throw std::logic_error(m_.type + ": a port needs a name");
    if (m_.findPort(name)) throw std::logic_error(m_.type + ": duplicate port '" + name + "'");
    PortSpec p;
    p.name = std::move(name);
    p.type = type;
    p.input = input;
    ports.push_back(std::move(p));
    return PortBuilder(ports.back());
}

PropertyBuilder ManifestBuilder::addProperty(std::string name, PropertyType type, std::optional<PropertyValue> def)
{
    if (name.empty()) throw std::logic_error(m_.type + ": a property needs a name");
    if (m_.findProperty(name)) throw std::logic_error(m_.type + ": duplicate property '" + name + "'");
    PropertySpec p;
    p.name = std::move(name);
    p.type = type;
    p.defaultValue = std::move(def);
    m_.properties.push_back(std::move(p));
    return PropertyBuilder(m_.properties.back());
}

void ManifestBuilder::declare(PropertySpec spec)
{
    if (spec.name.empty()) throw std::logic_error(m_.type + ": a property needs a name");
    if (m_.findProperty(spec.name)) throw std::logic_error(m_.type + ": duplicate property '" + spec.name + "'");
    if (spec.defaultValue) {
        try {
            validate(spec, *spec.defaultValue);
        } catch (const PropertyError& e) {
            throw std::logic_error(m_.type + ": the default of property '" + spec.name + "' " +
                                   formatValue(*spec.defaultValue) + ": " + e.what());
        }
    }
    m_.properties.push_back(std::move(spec));
}

PropertyBuilder ManifestBuilder::enumeration(std::string name, std::string defaultValue,
                                             std::vector<std::string> choices)
{
    if (std::find(choices.begin(), choices.end(), defaultValue) == choices.end()) {
        throw std::logic_error(m_.type + ": default '" + defaultValue + "' of enumeration '" + name +
                               "' is not one of its choices");
    }
    PropertyBuilder b = addProperty(std::move(name), PropertyType::Enum, PropertyValue(std::move(defaultValue)));
    m_.properties.back().choices = std::move(choices);
    return b;
}

std::string describeManifest(const Manifest& m)
{
    std::ostringstream out;
    out << m.type << "\n";
    if (!m.description.empty()) out << "  " << m.description << "\n";
    if (!m.library.empty()) out << "  plugin: " << m.library << "\n";
    out << "\n";
    describePorts(out, "Inputs", m.inputs);
    describePorts(out, "Outputs", m.outputs);
    describeProperties(out, m.properties);
    out << "\nScenario snippet:\n";
    snippet(out, m);
    return out.str();
}

}  // namespace smx
