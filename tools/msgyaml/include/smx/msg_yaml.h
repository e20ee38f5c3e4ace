// Every smx message as YAML and back, without compiled-in knowledge of the types: the structure is
// read from the IDL text (idl/*.idl, the same text `smx record` stores as MCAP schemas), and
// messages are read from and written to their CDR form (what Fast DDS serializes). `smx test`
// uses it for inline messages and for predicates on fields.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace smx::msg {
struct MessageType;
}

namespace smx::msgyaml {

// What is wrong and where: the IDL line, the field path, the YAML line.
class CodecError : public std::runtime_error
{
  public:
    using std::runtime_error::runtime_error;
};

struct DecodeOptions
{
    // Sequences of primitives longer than this are shown by their first elements and a last
    // string element "... N more" (display only; predicates use select()).
    size_t maxElements = SIZE_MAX;
};

class Schema
{
  public:
    // Parses the IDL subset smx uses: modules, structs, @key, primitive types (boolean, octet,
    // char, short, long, long long and their unsigned forms, float, double), string, nested
    // structs and sequence<T>. Throws CodecError with the line of anything else.
    static Schema parse(const std::string& idlText);

    // Accepts full names ("smx::msg::PointCloud") and unique short names ("PointCloud").
    bool has(const std::string& type) const;
    std::string fullName(const std::string& type) const; // throws CodecError naming known types

    // CDR with its 4-byte encapsulation header (as Fast DDS serializes) → a YAML map.
    YAML::Node decode(const std::string& type, const uint8_t* cdr, size_t size, const DecodeOptions& o = {}) const;
    // A YAML map → CDR with encapsulation header (plain CDR, little endian). Missing fields are
    // zero / empty; an unknown field, a wrong kind or an out-of-range number throws CodecError
    // naming the field path and the YAML line.
    std::vector<uint8_t> encode(const std::string& type, const YAML::Node& node) const;

    // The value at `path` in a CDR message without decoding the rest: "header.seq",
    // "segments[2].points", "xyz.size" (the length of a sequence). Sequences of primitives are
    // skipped without reading their elements, so this is cheap on VGA clouds. Throws CodecError
    // for a path that the type does not have (naming the fields it does have).
    YAML::Node select(const std::string& type, const uint8_t* cdr, size_t size, const std::string& path) const;

    // A message of `type` with a value other than the default in every field (numbers counting up
    // from 1, booleans true, strings naming their field, sequences of two elements): a template for
    // an inline message, and what the tests send through Fast DDS for every type.
    YAML::Node example(const std::string& type) const;

    struct Impl;
    Schema(const Schema&);
    Schema& operator=(const Schema&);
    Schema(Schema&&) noexcept;
    Schema& operator=(Schema&&) noexcept;
    ~Schema();

  private:
    Schema();
    std::unique_ptr<Impl> impl_;
};

// A predicate on one value. `condition` is a scalar (equal: numbers numerically, strings exactly,
// booleans) or a map of operators that must all hold: eq, ne, lt, le, gt, ge, in (a list),
// contains (substring, or element of a list), matches (ECMAScript regex on the text).
// On false, `why` says e.g. "segments.size = 3, expected ge 4". Throws CodecError for an unknown
// operator (with the YAML line).
bool matches(const YAML::Node& value, const YAML::Node& condition, const std::string& path, std::string* why);

// A typed sample (of an smx::msg::MessageType) as YAML, and a YAML map into a typed sample,
// through the type's own CDR serialization.
YAML::Node toYaml(const Schema& schema, const msg::MessageType& type, const void* sample, const DecodeOptions& o = {});
void fromYaml(const Schema& schema, const msg::MessageType& type, const YAML::Node& node, void* sample);
// The CDR bytes (with encapsulation header) of a typed sample.
std::vector<uint8_t> serialize(const msg::MessageType& type, const void* sample);

}  // namespace smx::msgyaml
