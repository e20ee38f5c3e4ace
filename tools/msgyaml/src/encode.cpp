// YAML → CDR: plain CDR, little endian, laid out as Fast CDR 1.x writes it (see decode.cpp).
#include "numbers.h"
#include "schema_impl.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace smx::msgyaml {

namespace {

const char* kindOf(const YAML::Node& n)
{
    switch (n.Type()) {
    case YAML::NodeType::Scalar:
        return "a scalar";
    case YAML::NodeType::Sequence:
        return "a sequence";
    case YAML::NodeType::Map:
        return "a map";
    default:
        return "nothing";
    }
}

class Writer
{
  public:
    Writer(const Schema::Impl& s) : s_(s) { out.assign({0x00, 0x01, 0x00, 0x00}); }

    void value(int type, const YAML::Node& n);

    std::vector<uint8_t> out;

  private:
    // "line 7: segments[2].centroid.x: 'abc' is not a number"
    [[noreturn]] void fail(const YAML::Node& n, const std::string& what) const
    {
        const int line = n.Mark().line;
        const std::string p = path_.empty() ? "(message)" : path_;
        if (line < 0) throw CodecError(fmt::format("{}: {}", p, what));
        throw CodecError(fmt::format("line {}: {}: {}", line + 1, p, what));
    }

    void align(size_t a)
    {
        while ((out.size() - 4) % a)
            out.push_back(0);
    }
    template <class T> void put(T v)
    {
        align(sizeof(T));
        uint8_t b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (__BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__) std::reverse(b, b + sizeof(T));
        out.insert(out.end(), b, b + sizeof(T));
    }
    void string(const Type& t, const YAML::Node& n);
    void sequence(const Type& t, const YAML::Node& n);
    void structure(const Struct& st, const YAML::Node& n);
    void primitive(Kind k, const YAML::Node& n);
    template <class T> void integer(Kind k, const YAML::Node& n);
    template <class T> void real(const YAML::Node& n);

    const Schema::Impl& s_;
    std::string path_;
};

bool absent(const YAML::Node& n)
{
    return !n.IsDefined() || n.IsNull();
}

void Writer::value(int type, const YAML::Node& n)
{
    const Type& t = s_.types[size_t(type)];
    switch (t.kind) {
    case Kind::String:
        return string(t, n);
    case Kind::Sequence:
        return sequence(t, n);
    case Kind::Struct:
        return structure(s_.structs[size_t(t.ref)], n);
    default:
        return primitive(t.kind, n);
    }
}

void Writer::string(const Type& t, const YAML::Node& n)
{
    std::string s;
    if (!absent(n)) {
        if (!n.IsScalar()) fail(n, fmt::format("expected a string, got {}", kindOf(n)));
        s = n.Scalar();
    }
    if (s.find('\0') != std::string::npos) fail(n, "a string cannot contain NUL");
    if (t.bound && s.size() > t.bound)
        fail(n, fmt::format("{} characters, more than the bound {} of {}", s.size(), t.bound, "string"));
    put<uint32_t>(uint32_t(s.size() + 1));
    out.insert(out.end(), s.begin(), s.end());
    out.push_back(0);
}

void Writer::sequence(const Type& t, const YAML::Node& n)
{
    if (absent(n)) return put<uint32_t>(0);
    if (!n.IsSequence()) fail(n, fmt::format("expected a sequence of {}, got {}", s_.typeName(t.ref), kindOf(n)));
    if (t.bound && n.size() > t.bound) fail(n, fmt::format("{} elements, more than the bound {}", n.size(), t.bound));
    put<uint32_t>(uint32_t(n.size()));
    size_t i = 0;
    for (const YAML::Node& e : n) {
        Scope sc(path_, fmt::format("[{}]", i++));
        value(t.ref, e);
    }
}

void Writer::structure(const Struct& st, const YAML::Node& n)
{
    if (!absent(n) && !n.IsMap()) fail(n, fmt::format("expected a map (the fields of {}), got {}", st.name, kindOf(n)));
    if (!absent(n)) {
        for (const auto& kv : n) {
            const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "";
            if (!st.field(key)) {
                Scope sc(path_, key.empty() ? "?" : key);
                fail(kv.first, fmt::format("unknown field '{}' of {} (fields: {})", key, st.name, st.fieldList()));
            }
        }
    }
    for (const Field& f : st.fields) {
        Scope sc(path_, f.name);
        value(f.type, absent(n) ? YAML::Node() : n[f.name]);
    }
}

template <class T> void Writer::integer(Kind k, const YAML::Node& n)
{
    const std::string& s = n.Scalar();
    bool negative = false;
    uint64_t magnitude = 0;
    const auto outOfRange = [&] {
        fail(n, fmt::format("{} is out of range of {} ({}..{})", s, detail::kindName(k), +std::numeric_limits<T>::min(),
                            +std::numeric_limits<T>::max()));
    };
    if (!detail::parseInteger(s, negative, magnitude)) {
        // 3.0 and 1e3 are integers too; 3.5 is not.
        long double v = 0;
        if (!detail::parseReal(s, v)) fail(n, fmt::format("'{}' is not a number", s));
        if (!std::isfinite(v) || v != std::floor(v))
            fail(n, fmt::format("'{}' is not an integer ({})", s, detail::kindName(k)));
        if (std::fabs(v) > 1.8446744073709551615e19L) outOfRange();
        negative = v < 0;
        magnitude = uint64_t(std::fabs(v));
    }
    if (negative && magnitude > 0) {
        if (!std::is_signed_v<T> || magnitude - 1 > uint64_t(std::numeric_limits<T>::max())) outOfRange();
        put<T>(T(-int64_t(magnitude - 1) - 1));
    } else {
        if (magnitude > uint64_t(std::numeric_limits<T>::max())) outOfRange();
        put<T>(T(magnitude));
    }
}

template <class T> void Writer::real(const YAML::Node& n)
{
    const std::string& s = n.Scalar();
    long double v = 0;
    if (!detail::parseReal(s, v)) fail(n, fmt::format("'{}' is not a number", s));
    if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<T>::max())
        fail(n, fmt::format("{} is out of range of {}", s, sizeof(T) == 4 ? "float" : "double"));
    // Parsed again at the field's own precision: the shortest text of a float reads back exactly.
    T x;
    if constexpr (sizeof(T) == 4)
        x = std::isfinite(v) ? std::strtof(s.c_str(), nullptr) : float(v);
    else
        x = std::isfinite(v) ? std::strtod(s.c_str(), nullptr) : double(v);
    put<T>(x);
}

void Writer::primitive(Kind k, const YAML::Node& n)
{
    if (!absent(n) && !n.IsScalar()) fail(n, fmt::format("expected a scalar, got {}", kindOf(n)));
    if (absent(n)) { // a missing field is zero
        const size_t size = detail::primitiveSize(k);
        align(size);
        out.insert(out.end(), size, 0);
        return;
    }
    switch (k) {
    case Kind::Bool: {
        bool b = false;
        const std::string& s = n.Scalar();
        if (!detail::parseBool(s, b) && s != "0" && s != "1")
            fail(n, fmt::format("'{}' is not a boolean (true or false)", s));
        return put<uint8_t>(uint8_t(b || s == "1"));
    }
    case Kind::Char: {
        const std::string& s = n.Scalar();
        if (s.size() > 1) fail(n, fmt::format("'{}' is not one character", s));
        return put<uint8_t>(uint8_t(s.empty() ? 0 : s[0]));
    }
    default: // the numbers
        return detail::withNumberType(k, [&](auto zero) {
            using T = decltype(zero);
            if constexpr (std::is_floating_point_v<T>)
                real<T>(n);
            else
                integer<T>(k, n);
        });
    }
}

} // namespace

std::vector<uint8_t> Schema::encode(const std::string& type, const YAML::Node& node) const
{
    const int s = impl_->structIndex(type);
    Writer w(*impl_);
    w.value(impl_->structType[size_t(s)], node);
    return std::move(w.out);
}

} // namespace smx::msgyaml
