// What a component type declares about itself: description, ports and properties.
// Built by the type's static `describe(ManifestBuilder&)`, read by the scenario validator, by
// `smx component describe` and by the host.
#pragma once

#include <smx/property.h>

#include <smx/msg/registry.h>

#include <string>
#include <vector>

namespace smx {

struct PortSpec
{
    std::string name;
    const msg::MessageType* type = nullptr;
    bool input = false;
    bool required = true;  // inputs only: onConnect waits for a matched writer
    std::string description;
    std::string defaultTopic;  // empty: "/<component>/<port>"
    std::string qosProfile;    // a reader/writer profile of config/dds/smx_qos.xml; empty: smx_reader / smx_writer
};

struct Manifest
{
    std::string type;
    std::string description;
    std::string library;  // plugin file it was loaded from
    std::string buildId;  // "<file name>@<GNU build id, hex>" of that file (the file name alone when it has none)
    std::vector<PortSpec> inputs;
    std::vector<PortSpec> outputs;
    std::vector<PropertySpec> properties;

    const PortSpec* findInput(const std::string& name) const;
    const PortSpec* findOutput(const std::string& name) const;
    const PortSpec* findPort(const std::string& name) const;
    const PropertySpec* findProperty(const std::string& name) const;
};

class PropertyBuilder
{
  public:
    explicit PropertyBuilder(PropertySpec& s) : spec_(s) {}
    PropertyBuilder& unit(std::string u) { spec_.unit = std::move(u); return *this; }
    PropertyBuilder& description(std::string d) { spec_.description = std::move(d); return *this; }
    PropertyBuilder& range(double lo, double hi) { spec_.min = lo; spec_.max = hi; return *this; }
    PropertyBuilder& min(double lo) { spec_.min = lo; return *this; }
    PropertyBuilder& max(double hi) { spec_.max = hi; return *this; }
    PropertyBuilder& dynamic(bool d = true) { spec_.dynamic = d; return *this; }

  private:
    PropertySpec& spec_;
};

class PortBuilder
{
  public:
    explicit PortBuilder(PortSpec& s) : spec_(s) {}
    PortBuilder& description(std::string d) { spec_.description = std::move(d); return *this; }
    PortBuilder& optional() { spec_.required = false; return *this; }
    PortBuilder& topic(std::string t) { spec_.defaultTopic = std::move(t); return *this; }
    // The XML QoS profile of this port's reader or writer (e.g. "smx_reader_deep").
    PortBuilder& qos(std::string profile) { spec_.qosProfile = std::move(profile); return *this; }

  private:
    PortSpec& spec_;
};

class ManifestBuilder
{
  public:
    explicit ManifestBuilder(Manifest& m) : m_(m) {}

    ManifestBuilder& description(std::string d) { m_.description = std::move(d); return *this; }

    template <class T>
    PortBuilder input(std::string name) { return addPort(m_.inputs, std::move(name), &msg::typeOf<T>(), true); }
    template <class T>
    PortBuilder output(std::string name) { return addPort(m_.outputs, std::move(name), &msg::typeOf<T>(), false); }

    // A property with a default value.
    template <class T>
    PropertyBuilder property(std::string name, T defaultValue)
    {
        using Stored = typename PropertyTraits<T>::Stored;
        return addProperty(std::move(name), PropertyTraits<T>::type, PropertyValue(Stored(defaultValue)));
    }
    PropertyBuilder property(std::string name, const char* defaultValue)
    {
        return property<std::string>(std::move(name), std::string(defaultValue));
    }
    // A property the scenario must set.
    template <class T>
    PropertyBuilder required(std::string name) { return addProperty(std::move(name), PropertyTraits<T>::type, std::nullopt); }
    // A string property restricted to `choices`.
    PropertyBuilder enumeration(std::string name, std::string defaultValue, std::vector<std::string> choices);
    // A whole spec (ParamBindings, params.h); its default must lie in its range and choices
    // (std::logic_error naming the type and property otherwise).
    void declare(PropertySpec spec);

  private:
    PortBuilder addPort(std::vector<PortSpec>& ports, std::string name, const msg::MessageType* type, bool input);
    PropertyBuilder addProperty(std::string name, PropertyType type, std::optional<PropertyValue> def);
    Manifest& m_;
};

// `smx component describe`: ports, properties with defaults and units, and a scenario snippet.
std::string describeManifest(const Manifest& m);

}  // namespace smx
