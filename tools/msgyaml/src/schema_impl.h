// The parsed IDL: structs and the types of their fields, shared by the parser, the codec and select.
#pragma once

#include <smx/msg_yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace smx::msgyaml::detail {

enum class Kind {
    Bool,
    Octet,
    Char,
    Short,
    UShort,
    Long,
    ULong,
    LongLong,
    ULongLong,
    Float,
    Double,
    String,
    Struct,
    Sequence
};

inline bool isPrimitive(Kind k)
{
    return k != Kind::String && k != Kind::Struct && k != Kind::Sequence;
}

// Calls f with a zero of the C++ type of a numeric kind (octet, the integers, float, double) and
// returns what it returns; a default-constructed result for the other kinds (boolean, char too).
template <class F> auto withNumberType(Kind k, F&& f) -> decltype(f(int32_t{}))
{
    switch (k) {
    case Kind::Octet:
        return f(uint8_t{});
    case Kind::Short:
        return f(int16_t{});
    case Kind::UShort:
        return f(uint16_t{});
    case Kind::Long:
        return f(int32_t{});
    case Kind::ULong:
        return f(uint32_t{});
    case Kind::LongLong:
        return f(int64_t{});
    case Kind::ULongLong:
        return f(uint64_t{});
    case Kind::Float:
        return f(float{});
    case Kind::Double:
        return f(double{});
    default:
        return decltype(f(int32_t{}))();
    }
}

// Bytes (and CDR alignment) of a primitive.
size_t primitiveSize(Kind k);
// As in IDL: "unsigned long".
const char* kindName(Kind k);

struct Type
{
    Kind kind = Kind::Long;
    int ref = -1;       // Struct: index in Schema::Impl::structs; Sequence: element index in types
    uint32_t bound = 0; // string<N>, sequence<T, N>; 0: unbounded
};

struct Field
{
    std::string name;
    int type = -1; // index in Schema::Impl::types
    bool key = false;
    int line = 0;
};

struct Struct
{
    std::string name; // full name, e.g. "smx::msg::base::Header"
    std::vector<Field> fields;
    int line = 0;

    const Field* field(const std::string& n) const;
    std::string fieldList() const; // "source, seq, stamp_ns, frame_id"
};

// Appends ".name" / "[i]" to an error path for the life of the object (the encoder's and the
// decoder's messages name the field).
struct Scope
{
    Scope(std::string& p, const std::string& add) : p_(p), n_(p.size())
    {
        p_ += (p_.empty() || add[0] == '[') ? add : "." + add;
    }
    ~Scope() { p_.resize(n_); }
    std::string& p_;
    size_t n_;
};

} // namespace smx::msgyaml::detail

namespace smx::msgyaml {

// The sources of the library name the parsed IDL's pieces without detail::.
using detail::Field;
using detail::Kind;
using detail::Scope;
using detail::Struct;
using detail::Type;

struct Schema::Impl
{
    std::vector<detail::Type> types;
    std::vector<detail::Struct> structs;
    std::map<std::string, int> byName; // full name -> index in structs
    std::vector<int> structType;       // index in structs -> the index in types of a Struct type of it

    int find(const std::string& name) const;        // full or unique short name; -1 when unknown or ambiguous
    int structIndex(const std::string& name) const; // throws CodecError naming the known types
    std::string typeName(int type) const;           // as in IDL: "unsigned long", "sequence<smx::msg::Segment>"
};

} // namespace smx::msgyaml
