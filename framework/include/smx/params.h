// Properties bound to a parameter struct (issue 28): a property is declared once, from the struct's
// member, with its default read from a default-constructed struct, and its value (at start and, for
// dynamic ones, when changed) applied to a struct. No default is written twice.
//
//   static const smx::ParamBindings<Params>& bindings()
//   {
//       return smx::bindOnce<Params>([](smx::ParamBindings<Params>& b) {
//           b.bind("push_distance", &Params::distance).unit("m").range(0.1, 0.2).description("...");
//           b.bind<float>("min_motion", [](Params& p) -> float& { return p.motion.minMotion; }).unit("m");
//       });
//   }
//   static void describe(ManifestBuilder& m) { bindings().declare(m); }
//   void onInit() override { applyProperties(bindings(), params_); }
#pragma once

#include <smx/manifest.h>
#include <smx/property.h>

#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace smx {

template <class P>
class ParamBindings
{
  public:
    // A property bound to a data member of P (bool, an integer, float or double, std::string, or a
    // std::vector of double, int64_t or std::string).
    template <class M>
    PropertyBuilder bind(std::string name, M P::*member)
    {
        return bind<M>(std::move(name), [member](P& p) -> M& { return p.*member; });
    }
    // A property bound to what `access` returns a reference to (a member of a member).
    template <class M, class F>
    PropertyBuilder bind(std::string name, F access)
    {
        static_assert(!std::is_enum_v<M>, "an enum member is bound with bindEnum (its names)");
        Binding& b = add(std::move(name), typeOf<M>());
        b.fill = [access](P& p, PropertySpec& spec) { spec.defaultValue = store(access(p)); };
        b.apply = [access, n = b.spec.name](P& p, const PropertyValue& v) { access(p) = load<M>(v, n); };
        return PropertyBuilder(b.spec);
    }
    // An enum member, as a string property with these names.
    template <class E>
    PropertyBuilder bindEnum(std::string name, E P::*member, std::vector<std::pair<std::string, E>> names)
    {
        Binding& b = add(std::move(name), PropertyType::Enum);
        for (const auto& [n, e] : names) b.spec.choices.push_back(n);
        b.fill = [member, names](P& p, PropertySpec& spec) {
            for (const auto& [n, e] : names)
                if (p.*member == e) spec.defaultValue = PropertyValue(n);
            if (!spec.defaultValue) throw std::logic_error("property '" + spec.name + "': the default has no name");
        };
        b.apply = [member, names, n = b.spec.name](P& p, const PropertyValue& v) {
            const std::string& s = std::get<std::string>(v);
            for (const auto& [name, e] : names)
                if (name == s) {
                    p.*member = e;
                    return;
                }
            throw std::invalid_argument("property '" + n + "': no value named '" + s + "'");
        };
        return PropertyBuilder(b.spec);
    }

    // Every property of `part` (the bindings of a member struct Q of P, as `access` returns it), in its
    // order: a part's properties are declared once, in the part, and shared by the structs that hold it.
    template <class Q, class F>
    void include(const ParamBindings<Q>& part, F access)
    {
        for (const auto& pb : part.bindings_) {
            Binding& b = add(pb.spec.name, pb.spec.type);
            b.spec = pb.spec;
            b.fill = [fill = pb.fill, access](P& p, PropertySpec& spec) { fill(access(p), spec); };
            b.apply = [apply = pb.apply, access](P& p, const PropertyValue& v) { apply(access(p), v); };
        }
    }

    // Declares every bound property in `m`, in the order bound, its default read from `defaults`.
    void declare(ManifestBuilder& m, P defaults = P{}) const
    {
        for (const Binding& b : bindings_) {
            PropertySpec spec = b.spec;
            b.fill(defaults, spec);
            m.declare(std::move(spec));
        }
    }
    // Applies every bound property's value, as `value(name)` gives it, to `p`.
    template <class ValueOf>
    void apply(P& p, const ValueOf& value) const
    {
        for (const Binding& b : bindings_) b.apply(p, value(b.spec.name));
    }
    // Only the dynamic ones (to re-read while running).
    template <class ValueOf>
    void applyDynamic(P& p, const ValueOf& value) const
    {
        for (const Binding& b : bindings_)
            if (b.spec.dynamic) b.apply(p, value(b.spec.name));
    }
    std::vector<std::string> names() const
    {
        std::vector<std::string> out;
        for (const Binding& b : bindings_) out.push_back(b.spec.name);
        return out;
    }

  private:
    template <class>
    friend class ParamBindings;
    struct Binding
    {
        PropertySpec spec;  // all but the default, which fill() reads from the defaults
        std::function<void(P&, PropertySpec&)> fill;
        std::function<void(P&, const PropertyValue&)> apply;
    };
    Binding& add(std::string name, PropertyType type)
    {
        for (const Binding& b : bindings_)
            if (b.spec.name == name) throw std::logic_error("property '" + name + "' is bound twice");
        Binding& b = bindings_.emplace_back();
        b.spec.name = std::move(name);
        b.spec.type = type;
        return b;
    }
    template <class M>
    static constexpr PropertyType typeOf()
    {
        if constexpr (std::is_same_v<M, bool>) return PropertyType::Bool;
        else if constexpr (std::is_integral_v<M>) return PropertyType::Int;
        else if constexpr (std::is_floating_point_v<M>) return PropertyType::Double;
        else if constexpr (std::is_same_v<M, std::vector<double>>) return PropertyType::DoubleList;
        else if constexpr (std::is_same_v<M, std::vector<int64_t>>) return PropertyType::IntList;
        else if constexpr (std::is_same_v<M, std::vector<std::string>>) return PropertyType::StringList;
        else {
            static_assert(std::is_same_v<M, std::string>,
                          "bind a bool, an integer, float, double, std::string or a std::vector of double, int64_t "
                          "or std::string");
            return PropertyType::String;
        }
    }
    template <class M>
    static PropertyValue store(const M& v)
    {
        if constexpr (std::is_same_v<M, bool>) return PropertyValue(v);
        else if constexpr (std::is_integral_v<M>) return PropertyValue(static_cast<int64_t>(v));
        else if constexpr (std::is_same_v<M, float>) return PropertyValue(floatAsDouble(v));
        else if constexpr (std::is_floating_point_v<M>) return PropertyValue(static_cast<double>(v));
        else return PropertyValue(v);
    }
    template <class M>
    static M load(const PropertyValue& v, const std::string& name)
    {
        if constexpr (std::is_same_v<M, bool>) {
            return std::get<bool>(v);
        } else if constexpr (std::is_integral_v<M>) {
            const int64_t i = std::get<int64_t>(v);
            if constexpr (std::is_unsigned_v<M>)
                if (i < 0) throw std::invalid_argument("property '" + name + "': " + std::to_string(i) + " is negative");
            return static_cast<M>(i);
        } else if constexpr (std::is_floating_point_v<M>) {
            return static_cast<M>(std::get<double>(v));
        } else {
            return std::get<M>(v);  // std::string and the lists are stored as they are
        }
    }
    // The double a float default reads as (0.15f: 0.15, not 0.15000000596...): its shortest decimal.
    static double floatAsDouble(float f)
    {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof(buf), f);
        return std::strtod(std::string(buf, r.ptr).c_str(), nullptr);
    }
    std::deque<Binding> bindings_;  // stable: the builders returned by bind() point into it
};

// The bindings `bind` makes (a lambda that binds P's members), made on first use and kept for the
// program's life: what a component's bindings() returns. One set per lambda (each has its own type).
template <class P, class F>
const ParamBindings<P>& bindOnce(F bind)
{
    static const ParamBindings<P> made = [&bind] {
        ParamBindings<P> b;
        bind(b);
        return b;
    }();
    return made;
}

}  // namespace smx
