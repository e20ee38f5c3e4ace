// The IDL subset of idl/*.idl: modules, structs, @key, primitives, string, nested structs, sequence<T>.
#include "schema_impl.h"

#include <fmt/format.h>

#include <cctype>
#include <functional>
#include <set>

namespace smx::msgyaml {

namespace {

struct Token
{
    std::string text; // "" at the end
    int line = 0;
};

[[noreturn]] void fail(int line, const std::string& what)
{
    throw CodecError(fmt::format("IDL line {}: {}", line, what));
}

// Identifiers, numbers, "::" and single punctuation; comments and preprocessor lines skipped.
std::vector<Token> tokenize(const std::string& s)
{
    std::vector<Token> out;
    int line = 1;
    size_t i = 0;
    bool lineStart = true;
    while (i < s.size()) {
        const char c = s[i];
        if (c == '\n') {
            ++line, ++i, lineStart = true;
            continue;
        }
        if (std::isspace(static_cast<unsigned char>(c))) {
            ++i;
            continue;
        }
        if (c == '#' && lineStart) { // #include, #pragma: the text comes without them, the files with
            while (i < s.size() && s[i] != '\n')
                ++i;
            continue;
        }
        lineStart = false;
        if (s.compare(i, 2, "//") == 0) {
            while (i < s.size() && s[i] != '\n')
                ++i;
        } else if (s.compare(i, 2, "/*") == 0) {
            const int start = line;
            size_t end = s.find("*/", i + 2);
            if (end == std::string::npos) fail(start, "comment '/*' is not closed");
            for (size_t j = i; j < end; ++j)
                line += s[j] == '\n';
            i = end + 2;
        } else if (std::isalnum(static_cast<unsigned char>(c)) || c == '_') {
            size_t j = i;
            while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_'))
                ++j;
            out.push_back({s.substr(i, j - i), line});
            i = j;
        } else if (s.compare(i, 2, "::") == 0) {
            out.push_back({"::", line});
            i += 2;
        } else if (std::string("{}<>;,@()[]:=").find(c) != std::string::npos) {
            out.push_back({std::string(1, c), line});
            ++i;
        } else {
            fail(line, fmt::format("unexpected character '{}'", c));
        }
    }
    out.push_back({"", line});
    return out;
}

struct PendingRef
{
    int type;                       // index in types, to become a Struct reference
    std::string name;               // as written, e.g. "base::Header"
    std::vector<std::string> scope; // the modules it was written in
    int line;
};

class Parser
{
  public:
    Parser(const std::string& text, Schema::Impl& out) : t_(tokenize(text)), out_(out) {}

    void run()
    {
        definitions(false);
        resolve();
        checkNoCycles();
        for (size_t i = 0; i < out_.structs.size(); ++i)
            out_.structType.push_back(add({Kind::Struct, int(i)}));
    }

  private:
    const Token& peek() const { return t_[i_]; }
    const Token& next() { return t_[i_ < t_.size() - 1 ? i_++ : i_]; }
    bool accept(const std::string& s)
    {
        if (peek().text != s) return false;
        ++i_;
        return true;
    }
    void expect(const std::string& s, const char* where)
    {
        if (peek().text != s) fail(peek().line, fmt::format("expected '{}' {}, got {}", s, where, shown(peek())));
        ++i_;
    }
    static std::string shown(const Token& t) { return t.text.empty() ? "the end" : "'" + t.text + "'"; }
    std::string identifier(const char* what)
    {
        const Token& tk = peek();
        if (tk.text.empty() || !(std::isalpha(static_cast<unsigned char>(tk.text[0])) || tk.text[0] == '_'))
            fail(tk.line, fmt::format("expected {}, got {}", what, shown(tk)));
        return next().text;
    }

    void definitions(bool inModule)
    {
        while (!peek().text.empty()) {
            if (inModule && peek().text == "}") return;
            const Token& tk = next();
            if (tk.text == "module") {
                scope_.push_back(identifier("a module name"));
                expect("{", "after the module name");
                definitions(true);
                expect("}", "at the end of the module");
                expect(";", "after the module's '}'");
                scope_.pop_back();
            } else if (tk.text == "struct") {
                structDefinition();
            } else {
                fail(tk.line, fmt::format("unsupported IDL {} (smx messages use modules and structs only)", shown(tk)));
            }
        }
        if (inModule) fail(peek().line, "module is not closed ('}' missing)");
    }

    std::string scoped(const std::string& name) const
    {
        std::string s;
        for (const auto& m : scope_)
            s += m + "::";
        return s + name;
    }

    void structDefinition()
    {
        Struct st;
        st.line = peek().line;
        st.name = scoped(identifier("a struct name"));
        if (accept(";")) return; // forward declaration
        if (peek().text == ":") fail(peek().line, "struct inheritance is not supported");
        expect("{", "after the struct name");
        while (!accept("}")) {
            if (peek().text.empty()) fail(st.line, fmt::format("struct {} is not closed ('}}' missing)", st.name));
            member(st);
        }
        expect(";", "after the struct's '}'");
        if (st.fields.empty()) fail(st.line, fmt::format("struct {} has no members", st.name));
        if (out_.byName.count(st.name)) fail(st.line, fmt::format("struct {} is defined twice", st.name));
        out_.byName[st.name] = int(out_.structs.size());
        out_.structs.push_back(std::move(st));
    }

    void member(Struct& st)
    {
        bool key = false;
        while (accept("@")) {
            const int line = peek().line;
            const std::string a = identifier("an annotation name");
            if (a != "key") fail(line, fmt::format("unsupported annotation @{}", a));
            key = true;
            if (accept("(")) {
                const std::string v = next().text;
                if (v != "TRUE" && v != "true") fail(line, "only @key or @key(TRUE) is supported");
                expect(")", "after @key(TRUE");
            }
        }
        const int type = typeSpec();
        do {
            Field f;
            f.line = peek().line;
            f.name = identifier("a member name");
            f.type = type;
            f.key = key;
            if (peek().text == "[") fail(peek().line, fmt::format("array member '{}' is not supported", f.name));
            if (st.field(f.name)) fail(f.line, fmt::format("member '{}' of {} is declared twice", f.name, st.name));
            st.fields.push_back(std::move(f));
        } while (accept(","));
        expect(";", "after the member");
    }

    int add(Type t)
    {
        out_.types.push_back(t);
        return int(out_.types.size()) - 1;
    }

    uint32_t bound()
    {
        const Token& tk = next();
        if (tk.text.empty() || !std::isdigit(static_cast<unsigned char>(tk.text[0])))
            fail(tk.line, fmt::format("expected a bound (a number), got {}", shown(tk)));
        try {
            return uint32_t(std::stoul(tk.text, nullptr, 0));
        } catch (const std::exception&) {
            fail(tk.line, fmt::format("bad bound '{}'", tk.text));
        }
    }

    int typeSpec()
    {
        const Token tk = next();
        static const std::map<std::string, Kind> simple = {{"boolean", Kind::Bool}, {"octet", Kind::Octet},
                                                           {"char", Kind::Char},    {"short", Kind::Short},
                                                           {"float", Kind::Float},  {"double", Kind::Double}};
        if (auto s = simple.find(tk.text); s != simple.end()) return add({s->second});
        if (tk.text == "long") {
            if (peek().text == "double") fail(tk.line, "long double is not supported");
            return add({accept("long") ? Kind::LongLong : Kind::Long});
        }
        if (tk.text == "unsigned") {
            if (accept("short")) return add({Kind::UShort});
            expect("long", "after 'unsigned'");
            return add({accept("long") ? Kind::ULongLong : Kind::ULong});
        }
        if (tk.text == "string") {
            Type t{Kind::String};
            if (accept("<")) t.bound = bound(), expect(">", "after the string bound");
            return add(t);
        }
        if (tk.text == "sequence") {
            expect("<", "after 'sequence'");
            Type t{Kind::Sequence};
            t.ref = typeSpec();
            if (accept(",")) t.bound = bound();
            expect(">", "at the end of the sequence type");
            return add(t);
        }
        static const std::set<std::string> unsupported = {"wchar",  "wstring", "any",    "fixed",  "map",
                                                          "int8",   "uint8",   "int16",  "uint16", "int32",
                                                          "uint32", "int64",   "uint64", "Object", "ValueBase"};
        if (unsupported.count(tk.text)) fail(tk.line, fmt::format("type '{}' is not supported", tk.text));
        // A struct by (scoped) name; resolved when everything is read.
        std::string name = tk.text;
        if (name == "::")
            name += identifier("a type name");
        else if (name.empty() || !(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_'))
            fail(tk.line, fmt::format("expected a type, got {}", shown(tk)));
        while (accept("::"))
            name += "::" + identifier("a type name");
        const int t = add({Kind::Struct});
        pending_.push_back({t, name, scope_, tk.line});
        return t;
    }

    // IDL scoping: the name in the innermost enclosing module first, then outwards.
    void resolve()
    {
        for (const PendingRef& p : pending_) {
            int found = -1;
            if (p.name.rfind("::", 0) == 0) {
                auto it = out_.byName.find(p.name.substr(2));
                if (it != out_.byName.end()) found = it->second;
            } else {
                for (size_t n = p.scope.size() + 1; n-- > 0 && found < 0;) {
                    std::string full;
                    for (size_t k = 0; k < n; ++k)
                        full += p.scope[k] + "::";
                    auto it = out_.byName.find(full + p.name);
                    if (it != out_.byName.end()) found = it->second;
                }
            }
            if (found < 0) fail(p.line, fmt::format("unknown type '{}'", p.name));
            out_.types[size_t(p.type)].ref = found;
        }
    }

    // A struct that contains itself (directly, through members or sequences) has no finite CDR form here.
    void checkNoCycles()
    {
        std::vector<int> state(out_.structs.size(), 0); // 0 new, 1 on the path, 2 done
        std::function<void(int)> visit = [&](int s) {
            state[size_t(s)] = 1;
            for (const Field& f : out_.structs[size_t(s)].fields) {
                int t = f.type;
                while (out_.types[size_t(t)].kind == Kind::Sequence)
                    t = out_.types[size_t(t)].ref;
                if (out_.types[size_t(t)].kind != Kind::Struct) continue;
                const int r = out_.types[size_t(t)].ref;
                if (state[size_t(r)] == 1)
                    fail(f.line,
                         fmt::format("struct {} contains itself (member '{}')", out_.structs[size_t(r)].name, f.name));
                if (state[size_t(r)] == 0) visit(r);
            }
            state[size_t(s)] = 2;
        };
        for (size_t s = 0; s < out_.structs.size(); ++s)
            if (state[s] == 0) visit(int(s));
    }

    std::vector<Token> t_;
    size_t i_ = 0;
    Schema::Impl& out_;
    std::vector<std::string> scope_;
    std::vector<PendingRef> pending_;
};

} // namespace

namespace detail {

size_t primitiveSize(Kind k)
{
    if (k == Kind::Bool || k == Kind::Char) return 1;
    return withNumberType(k, [](auto zero) { return sizeof(zero); }); // 0 for string, struct, sequence
}

const char* kindName(Kind k)
{
    switch (k) {
    case Kind::Bool:
        return "boolean";
    case Kind::Octet:
        return "octet";
    case Kind::Char:
        return "char";
    case Kind::Short:
        return "short";
    case Kind::UShort:
        return "unsigned short";
    case Kind::Long:
        return "long";
    case Kind::ULong:
        return "unsigned long";
    case Kind::LongLong:
        return "long long";
    case Kind::ULongLong:
        return "unsigned long long";
    case Kind::Float:
        return "float";
    case Kind::Double:
        return "double";
    case Kind::String:
        return "string";
    case Kind::Struct:
        return "struct";
    case Kind::Sequence:
        return "sequence";
    }
    return "?";
}

const Field* Struct::field(const std::string& n) const
{
    for (const Field& f : fields)
        if (f.name == n) return &f;
    return nullptr;
}

std::string Struct::fieldList() const
{
    std::string s;
    for (const Field& f : fields)
        s += (s.empty() ? "" : ", ") + f.name;
    return s;
}

} // namespace detail

int Schema::Impl::find(const std::string& name) const
{
    const std::string n = name.rfind("::", 0) == 0 ? name.substr(2) : name;
    if (auto it = byName.find(n); it != byName.end()) return it->second;
    int found = -1;
    for (const auto& [full, index] : byName) {
        if (full.size() >= n.size() + 2 && full.compare(full.size() - n.size(), n.size(), n) == 0 &&
            full.compare(full.size() - n.size() - 2, 2, "::") == 0) {
            if (found >= 0) return -1; // ambiguous
            found = index;
        }
    }
    return found;
}

int Schema::Impl::structIndex(const std::string& name) const
{
    const int i = find(name);
    if (i >= 0) return i;
    std::string known;
    std::string matching;
    const std::string suffix = "::" + name;
    for (const auto& [full, index] : byName) {
        known += (known.empty() ? "" : ", ") + full;
        if (full.size() > suffix.size() && full.compare(full.size() - suffix.size(), suffix.size(), suffix) == 0)
            matching += (matching.empty() ? "" : ", ") + full;
    }
    if (!matching.empty()) throw CodecError(fmt::format("type '{}' is ambiguous: {}", name, matching));
    throw CodecError(fmt::format("unknown type '{}' (known: {})", name, known));
}

std::string Schema::Impl::typeName(int type) const
{
    const Type& t = types[size_t(type)];
    switch (t.kind) {
    case Kind::String:
        return t.bound ? fmt::format("string<{}>", t.bound) : "string";
    case Kind::Struct:
        return structs[size_t(t.ref)].name;
    case Kind::Sequence:
        return fmt::format("sequence<{}{}>", typeName(t.ref), t.bound ? fmt::format(", {}", t.bound) : "");
    default:
        return detail::kindName(t.kind);
    }
}

Schema::Schema() : impl_(std::make_unique<Impl>()) {}
Schema::Schema(const Schema& o) : impl_(std::make_unique<Impl>(*o.impl_)) {}
Schema& Schema::operator=(const Schema& o)
{
    if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
    return *this;
}
Schema::Schema(Schema&&) noexcept = default;
Schema& Schema::operator=(Schema&&) noexcept = default;
Schema::~Schema() = default;

Schema Schema::parse(const std::string& idlText)
{
    Schema s;
    Parser(idlText, *s.impl_).run();
    return s;
}

bool Schema::has(const std::string& type) const
{
    return impl_->find(type) >= 0;
}

std::string Schema::fullName(const std::string& type) const
{
    return impl_->structs[size_t(impl_->structIndex(type))].name;
}

} // namespace smx::msgyaml
