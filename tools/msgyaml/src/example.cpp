// A message with every field set to a value other than its default, from the IDL.
#include "schema_impl.h"

#include <fmt/format.h>

namespace smx::msgyaml {

namespace {

struct Example
{
    const Schema::Impl& s;
    uint32_t k = 0; // counts the leaves

    YAML::Node value(int type, const std::string& name)
    {
        const Type& t = s.types[size_t(type)];
        switch (t.kind) {
        case Kind::Struct: {
            YAML::Node m(YAML::NodeType::Map);
            for (const Field& f : s.structs[size_t(t.ref)].fields)
                m.force_insert(f.name, value(f.type, f.name));
            return m;
        }
        case Kind::Sequence: {
            YAML::Node seq(YAML::NodeType::Sequence);
            if (detail::isPrimitive(s.types[size_t(t.ref)].kind)) seq.SetStyle(YAML::EmitterStyle::Flow);
            for (uint32_t i = 0; i < (t.bound && t.bound < 2 ? t.bound : 2); ++i)
                seq.push_back(value(t.ref, name));
            return seq;
        }
        case Kind::String: {
            std::string v = fmt::format("{} {}", name, ++k);
            if (t.bound && v.size() > t.bound) v = v.substr(0, t.bound);
            return YAML::Node(v);
        }
        case Kind::Bool:
            return ++k, YAML::Node("true");
        case Kind::Char:
            return YAML::Node(std::string(1, char('a' + ++k % 26)));
        case Kind::Octet:
            return YAML::Node(std::to_string(++k % 255 + 1));
        case Kind::Float:
        case Kind::Double:
            return YAML::Node(fmt::format("{}.25", ++k)); // exact in binary
        default:
            return YAML::Node(std::to_string(++k % 32767 + 1));
        }
    }
};

} // namespace

YAML::Node Schema::example(const std::string& type) const
{
    const int s = impl_->structIndex(type);
    return Example{*impl_}.value(impl_->structType[size_t(s)], "");
}

} // namespace smx::msgyaml
