// CDR → YAML (decode) and one value of a CDR message (select), from the parsed IDL.
// Plain CDR as Fast CDR 1.x writes it (DDS_CDR): each primitive aligned to its size relative to
// the first byte after the 4-byte encapsulation header; string = uint32 length with the NUL, the
// bytes, the NUL; sequence = uint32 count, then the elements (aligned only when there are any).
#include "numbers.h"
#include "schema_impl.h"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <type_traits>

namespace smx::msgyaml {

namespace {

// One step of a select path: a field, an index into a sequence, or the pseudo-field size.
struct Step
{
    enum What { FieldStep, IndexStep, SizeStep } what = FieldStep;
    std::string name; // field name
    size_t index = 0;
    std::string upTo; // the path up to and with this step, for messages
};

class Reader
{
  public:
    Reader(const Schema::Impl& s, int root, const uint8_t* cdr, size_t size) : s_(s), root_(root)
    {
        const std::string& name = s_.structs[size_t(root)].name;
        if (!cdr || size < 4)
            throw CodecError(fmt::format("{}: {} bytes, less than the 4-byte CDR encapsulation header", name, size));
        if (cdr[0] != 0 || cdr[1] > 1)
            throw CodecError(fmt::format("{}: encapsulation {:#04x}{:02x} is not plain CDR (0x0000 big endian, "
                                         "0x0001 little endian)",
                                         name, cdr[0], cdr[1]));
        d_ = cdr + 4;
        n_ = size - 4;
        const bool hostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
        swap_ = (cdr[1] == 1) != hostLittle;
    }

    YAML::Node value(int type, const DecodeOptions& o);
    void skip(int type);
    YAML::Node select(int type, const std::vector<Step>& steps, size_t k);

    std::string path;
    std::string where; // "select 'P' on T", for index errors

  private:
    [[noreturn]] void truncated(size_t need, const char* what) const
    {
        throw CodecError(fmt::format("{}: {}: the data ends at byte {} of {} ({} bytes needed for {})",
                                     s_.structs[size_t(root_)].name, path.empty() ? "(message)" : path,
                                     std::min(pos_, n_) + 4, n_ + 4, need, what));
    }
    void align(size_t a) { pos_ = (pos_ + a - 1) / a * a; }
    void need(size_t bytes, const char* what) const
    {
        if (pos_ > n_ || n_ - pos_ < bytes) truncated(bytes, what);
    }
    template <class T> T get(const char* what)
    {
        align(sizeof(T));
        need(sizeof(T), what);
        return load<T>();
    }
    // A number of kind k: "the unsigned long" in the message when the data ends before it.
    template <class T> T get(Kind k)
    {
        align(sizeof(T));
        if (pos_ > n_ || n_ - pos_ < sizeof(T)) truncated(sizeof(T), fmt::format("the {}", detail::kindName(k)).c_str());
        return load<T>();
    }
    // The T at the (aligned and checked) position.
    template <class T> T load()
    {
        uint8_t b[sizeof(T)];
        std::memcpy(b, d_ + pos_, sizeof(T));
        if (swap_) std::reverse(b, b + sizeof(T));
        T v;
        std::memcpy(&v, b, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    uint32_t count() { return get<uint32_t>("the length"); }
    std::string string();
    YAML::Node primitive(Kind k);
    YAML::Node sequence(const Type& t, const DecodeOptions& o);
    // Moves over `n` primitives of `k` without reading them.
    void skipPrimitives(Kind k, uint32_t n)
    {
        if (n == 0) return;
        const size_t size = detail::primitiveSize(k);
        align(size);
        need(size_t(n) * size, "the elements");
        pos_ += size_t(n) * size;
    }

    const Schema::Impl& s_;
    int root_;
    const uint8_t* d_ = nullptr;
    size_t n_ = 0;
    size_t pos_ = 0;
    bool swap_ = false;
};

std::string Reader::string()
{
    const uint32_t len = count();
    need(len, "the characters");
    std::string s(reinterpret_cast<const char*>(d_ + pos_), len);
    pos_ += len;
    if (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
}

YAML::Node Reader::primitive(Kind k)
{
    switch (k) {
    case Kind::Bool: {
        const uint8_t b = get<uint8_t>("the boolean");
        if (b > 1)
            throw CodecError(fmt::format("{}: {}: boolean byte {} at byte {} is neither 0 nor 1",
                                         s_.structs[size_t(root_)].name, path, b, pos_ + 3));
        return YAML::Node(b ? "true" : "false");
    }
    case Kind::Char: {
        const char c = char(get<uint8_t>("the char"));
        return YAML::Node(c ? std::string(1, c) : std::string());
    }
    default: // the numbers; an empty node for the other kinds
        return detail::withNumberType(k, [&](auto zero) {
            using T = decltype(zero);
            const T v = get<T>(k);
            if constexpr (std::is_floating_point_v<T>)
                return YAML::Node(detail::formatReal(v));
            else
                return YAML::Node(std::to_string(v));
        });
    }
}

YAML::Node Reader::sequence(const Type& t, const DecodeOptions& o)
{
    const uint32_t n = count();
    const Type& e = s_.types[size_t(t.ref)];
    YAML::Node seq(YAML::NodeType::Sequence);
    if (detail::isPrimitive(e.kind)) {
        seq.SetStyle(YAML::EmitterStyle::Flow);
        if (n > 0) { // the whole sequence first: a truncated one is reported as such, not as its element i
            const size_t size = detail::primitiveSize(e.kind);
            align(size);
            need(size_t(n) * size, "the elements");
        }
        const size_t shown = std::min<size_t>(n, o.maxElements);
        const size_t start = pos_;
        for (size_t i = 0; i < shown; ++i)
            seq.push_back(primitive(e.kind));
        if (shown < n) {
            pos_ = start;
            skipPrimitives(e.kind, n);
            seq.push_back(fmt::format("... {} more", n - shown));
        }
        return seq;
    }
    // Every element takes at least one byte: a count beyond the data is truncation, not a long loop.
    if (pos_ > n_ || n > n_ - pos_) truncated(n, "the elements");
    for (uint32_t i = 0; i < n; ++i) {
        Scope sc(path, fmt::format("[{}]", i));
        seq.push_back(value(t.ref, o));
    }
    return seq;
}

YAML::Node Reader::value(int type, const DecodeOptions& o)
{
    const Type& t = s_.types[size_t(type)];
    switch (t.kind) {
    case Kind::String:
        return YAML::Node(string());
    case Kind::Sequence:
        return sequence(t, o);
    case Kind::Struct: {
        YAML::Node m(YAML::NodeType::Map);
        for (const Field& f : s_.structs[size_t(t.ref)].fields) {
            Scope sc(path, f.name);
            m.force_insert(f.name, value(f.type, o));
        }
        return m;
    }
    default:
        return primitive(t.kind);
    }
}

void Reader::skip(int type)
{
    const Type& t = s_.types[size_t(type)];
    switch (t.kind) {
    case Kind::String: {
        const uint32_t len = count();
        need(len, "the characters");
        pos_ += len;
        return;
    }
    case Kind::Sequence: {
        const uint32_t n = count();
        const Type& e = s_.types[size_t(t.ref)];
        if (detail::isPrimitive(e.kind)) return skipPrimitives(e.kind, n);
        if (pos_ > n_ || n > n_ - pos_) truncated(n, "the elements");
        for (uint32_t i = 0; i < n; ++i) {
            Scope sc(path, fmt::format("[{}]", i));
            skip(t.ref);
        }
        return;
    }
    case Kind::Struct:
        for (const Field& f : s_.structs[size_t(t.ref)].fields) {
            Scope sc(path, f.name);
            skip(f.type);
        }
        return;
    default:
        skipPrimitives(t.kind, 1);
    }
}

YAML::Node Reader::select(int type, const std::vector<Step>& steps, size_t k)
{
    if (k == steps.size()) return value(type, DecodeOptions{});
    const Type& t = s_.types[size_t(type)];
    const Step& st = steps[k];
    if (t.kind == Kind::Struct) {
        for (const Field& f : s_.structs[size_t(t.ref)].fields) {
            Scope sc(path, f.name);
            if (f.name == st.name) return select(f.type, steps, k + 1);
            skip(f.type);
        }
    }
    // A sequence or a string (the steps were checked against the schema).
    const uint32_t n = count();
    if (st.what == Step::SizeStep) {
        if (t.kind == Kind::String) {
            need(n, "the characters");
            return YAML::Node(std::to_string(n > 0 && d_[pos_ + n - 1] == '\0' ? n - 1 : n));
        }
        return YAML::Node(std::to_string(n));
    }
    if (st.index >= n)
        throw CodecError(fmt::format("{}: {}: index {} out of range: {} has {} element{}", where, st.upTo, st.index,
                                     path, n, n == 1 ? "" : "s"));
    const Type& e = s_.types[size_t(t.ref)];
    if (detail::isPrimitive(e.kind)) {
        skipPrimitives(e.kind, uint32_t(st.index));
    } else {
        if (pos_ > n_ || n > n_ - pos_) truncated(n, "the elements");
        for (size_t i = 0; i < st.index; ++i) {
            Scope sc(path, fmt::format("[{}]", i));
            skip(t.ref);
        }
    }
    Scope sc(path, fmt::format("[{}]", st.index));
    return select(t.ref, steps, k + 1);
}

// "segments[2].centroid.x" → field, index, field, field; checked against the type before any data is read.
std::vector<Step> parsePath(const Schema::Impl& s, int root, const std::string& path)
{
    std::vector<Step> steps;
    const std::string where = fmt::format("select '{}' on {}", path, s.structs[size_t(root)].name);
    size_t i = 0;
    std::string upTo;
    while (i < path.size()) {
        size_t j = i;
        while (j < path.size() && path[j] != '.' && path[j] != '[')
            ++j;
        if (j == i) throw CodecError(fmt::format("{}: empty field name at character {}", where, i + 1));
        Step f;
        f.name = path.substr(i, j - i);
        upTo += (upTo.empty() ? "" : ".") + f.name;
        f.upTo = upTo;
        steps.push_back(f);
        while (j < path.size() && path[j] == '[') {
            const size_t close = path.find(']', j);
            const std::string num = close == std::string::npos ? "" : path.substr(j + 1, close - j - 1);
            if (num.empty() || num.find_first_not_of("0123456789") != std::string::npos)
                throw CodecError(fmt::format("{}: bad index '{}' (expected [N])", where, path.substr(j)));
            Step x;
            x.what = Step::IndexStep;
            x.index = std::stoull(num);
            upTo += "[" + num + "]";
            x.upTo = upTo;
            steps.push_back(x);
            j = close + 1;
        }
        if (j < path.size()) {
            if (path[j] != '.' || j + 1 == path.size())
                throw CodecError(fmt::format("{}: unexpected '{}' at character {}", where, path[j], j + 1));
            ++j;
        }
        i = j;
    }
    // Against the schema.
    int type = -1; // the root struct
    std::string at = s.structs[size_t(root)].name;
    for (Step& st : steps) {
        const Type* t = type < 0 ? nullptr : &s.types[size_t(type)];
        const Kind kind = t ? t->kind : Kind::Struct;
        const Struct* sct = kind == Kind::Struct ? &s.structs[size_t(t ? t->ref : root)] : nullptr;
        const std::string typeName = type < 0 ? s.structs[size_t(root)].name : s.typeName(type);
        if (st.what == Step::IndexStep) {
            if (kind != Kind::Sequence)
                throw CodecError(
                    fmt::format("{}: {} is {}, not a sequence: no index [{}]", where, at, typeName, st.index));
            type = t->ref;
        } else if (sct) {
            const Field* f = sct->field(st.name);
            if (!f)
                throw CodecError(fmt::format("{}: no field '{}' in {}{} (fields: {})", where, st.name, sct->name,
                                             type < 0 ? "" : " (" + at + ")", sct->fieldList()));
            type = f->type;
        } else if (st.name == "size" && (kind == Kind::Sequence || kind == Kind::String)) {
            st.what = Step::SizeStep;
        } else if (kind == Kind::Sequence) {
            throw CodecError(fmt::format("{}: {} is a {}: no field '{}' (use {}[i].{} or {}.size)", where, at, typeName,
                                         st.name, at, st.name, at));
        } else {
            throw CodecError(fmt::format("{}: {} is {}: no field '{}'{}", where, at,
                                         kind == Kind::String ? "a string" : typeName, st.name,
                                         kind == Kind::String ? " (a string has only .size)" : ""));
        }
        if (st.what == Step::SizeStep && &st != &steps.back())
            throw CodecError(fmt::format("{}: {}.size is a number: nothing after it", where, at));
        at = st.upTo;
    }
    return steps;
}

} // namespace

YAML::Node Schema::decode(const std::string& type, const uint8_t* cdr, size_t size, const DecodeOptions& o) const
{
    const int s = impl_->structIndex(type);
    Reader r(*impl_, s, cdr, size);
    return r.value(impl_->structType[size_t(s)], o);
}

YAML::Node Schema::select(const std::string& type, const uint8_t* cdr, size_t size, const std::string& path) const
{
    const int s = impl_->structIndex(type);
    const std::vector<Step> steps = parsePath(*impl_, s, path);
    Reader r(*impl_, s, cdr, size);
    r.where = fmt::format("select '{}' on {}", path, impl_->structs[size_t(s)].name);
    return r.select(impl_->structType[size_t(s)], steps, 0);
}

} // namespace smx::msgyaml
