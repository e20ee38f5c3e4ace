// Typed component properties: declared with default, unit, range and description, validated at load.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace YAML {
class Node;
}

namespace smx {

enum class PropertyType { Bool, Int, Double, String, Enum, IntList, DoubleList, StringList };

using PropertyValue = std::variant<bool, int64_t, double, std::string, std::vector<int64_t>, std::vector<double>,
                                   std::vector<std::string>>;

struct PropertySpec
{
    std::string name;
    PropertyType type = PropertyType::String;
    std::optional<PropertyValue> defaultValue;  // none: the property is required
    std::string unit;
    std::string description;
    std::optional<double> min;  // numeric types and lists of them: per element
    std::optional<double> max;
    std::vector<std::string> choices;  // Enum only
    bool dynamic = false;              // may be changed while running

    bool required() const { return !defaultValue.has_value(); }
};

// A value that does not fit its spec. `what()` names the problem, without location.
class PropertyError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

std::string typeName(PropertyType t);
// The value as it would be written in a scenario file (YAML flow style).
std::string formatValue(const PropertyValue& v);
// Checks range and choices; throws PropertyError.
void validate(const PropertySpec& spec, const PropertyValue& v);
// Converts a YAML node to the spec's type and validates it; throws PropertyError.
PropertyValue parseValue(const PropertySpec& spec, const YAML::Node& node);
// Parses a command-line value ("0.01", "[1, 2]", "true") as YAML, then as parseValue.
PropertyValue parseValue(const PropertySpec& spec, const std::string& text);

template <class T>
struct PropertyTraits;
template <> struct PropertyTraits<bool> { static constexpr PropertyType type = PropertyType::Bool; using Stored = bool; };
template <> struct PropertyTraits<int> { static constexpr PropertyType type = PropertyType::Int; using Stored = int64_t; };
template <> struct PropertyTraits<int64_t> { static constexpr PropertyType type = PropertyType::Int; using Stored = int64_t; };
template <> struct PropertyTraits<double> { static constexpr PropertyType type = PropertyType::Double; using Stored = double; };
template <> struct PropertyTraits<std::string> { static constexpr PropertyType type = PropertyType::String; using Stored = std::string; };
template <> struct PropertyTraits<std::vector<int64_t>> { static constexpr PropertyType type = PropertyType::IntList; using Stored = std::vector<int64_t>; };
template <> struct PropertyTraits<std::vector<double>> { static constexpr PropertyType type = PropertyType::DoubleList; using Stored = std::vector<double>; };
template <> struct PropertyTraits<std::vector<std::string>> { static constexpr PropertyType type = PropertyType::StringList; using Stored = std::vector<std::string>; };

// Reads a stored value as T (int from Int, double from Double, std::string from String or Enum, ...).
template <class T>
T propertyAs(const PropertyValue& v)
{
    using Stored = typename PropertyTraits<T>::Stored;
    return static_cast<T>(std::get<Stored>(v));
}

}  // namespace smx
