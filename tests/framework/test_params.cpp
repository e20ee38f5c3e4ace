// Properties bound to a parameter struct (params.h): declared from the members, defaults from the struct.
#include <smx/params.h>

#include <catch2/catch.hpp>

#include <map>

using namespace smx;

namespace {

struct Inner
{
    double gain = 0.25;
};

enum class Mode { Fast, Exact };

struct Params
{
    float distance = 0.15f;
    int count = 3;
    unsigned points = 300;
    bool enabled = true;
    std::string name = "camera";
    Inner inner;
    Mode mode = Mode::Exact;
    std::vector<double> position{0, -0.7, 0.7};
};

ParamBindings<Params> bindings()
{
    ParamBindings<Params> b;
    b.bind("distance", &Params::distance).unit("m").range(0.1, 0.2).description("how far").dynamic();
    b.bind("count", &Params::count).range(1, 20);
    b.bind("points", &Params::points).range(0, 1e6);
    b.bind("enabled", &Params::enabled);
    b.bind("name", &Params::name);
    b.bind<double>("gain", [](Params& p) -> double& { return p.inner.gain; }).range(0, 1);
    b.bindEnum("mode", &Params::mode, {{"fast", Mode::Fast}, {"exact", Mode::Exact}});
    b.bind("position", &Params::position).unit("m");
    return b;
}

Manifest declared(const ParamBindings<Params>& b, Params defaults = {})
{
    Manifest m;
    m.type = "Test";
    ManifestBuilder builder(m);
    b.declare(builder, defaults);
    return m;
}

}  // namespace

TEST_CASE("params: each property is declared from its member, its default read from the struct")
{
    const Manifest m = declared(bindings());
    REQUIRE(m.properties.size() == 8);
    CHECK(m.findProperty("position")->type == PropertyType::DoubleList);
    CHECK(std::get<std::vector<double>>(*m.findProperty("position")->defaultValue) == std::vector<double>{0, -0.7, 0.7});
    const PropertySpec* d = m.findProperty("distance");
    REQUIRE(d);
    CHECK(d->type == PropertyType::Double);
    CHECK(std::get<double>(*d->defaultValue) == 0.15);  // the float's decimal, not 0.15000000596
    CHECK(d->unit == "m");
    CHECK(d->min == 0.1);
    CHECK(d->max == 0.2);
    CHECK(d->dynamic);
    CHECK(d->description == "how far");
    CHECK(std::get<int64_t>(*m.findProperty("count")->defaultValue) == 3);
    CHECK(m.findProperty("count")->type == PropertyType::Int);
    CHECK(std::get<int64_t>(*m.findProperty("points")->defaultValue) == 300);
    CHECK(std::get<bool>(*m.findProperty("enabled")->defaultValue));
    CHECK(std::get<std::string>(*m.findProperty("name")->defaultValue) == "camera");
    CHECK(std::get<double>(*m.findProperty("gain")->defaultValue) == 0.25);
    const PropertySpec* mode = m.findProperty("mode");
    CHECK(mode->type == PropertyType::Enum);
    CHECK(mode->choices == std::vector<std::string>{"fast", "exact"});
    CHECK(std::get<std::string>(*mode->defaultValue) == "exact");
}

TEST_CASE("params: other defaults (a preset) give other declared defaults; one outside the range is refused")
{
    Params p2;
    p2.count = 7;
    p2.mode = Mode::Fast;
    const Manifest m = declared(bindings(), p2);
    CHECK(std::get<int64_t>(*m.findProperty("count")->defaultValue) == 7);
    CHECK(std::get<std::string>(*m.findProperty("mode")->defaultValue) == "fast");
    Params bad;
    bad.distance = 0.5f;
    try {
        (void)declared(bindings(), bad);
        FAIL("a default outside its range was declared");
    } catch (const std::logic_error& e) {
        CHECK(std::string(e.what()) == "Test: the default of property 'distance' 0.5: value 0.5 is out of range [0.1, 0.2] m");
    }
}

TEST_CASE("params: values are applied to the struct, nested members and enums too; dynamic ones alone")
{
    const ParamBindings<Params> b = bindings();
    std::map<std::string, PropertyValue> values = {
        {"distance", 0.12}, {"count", int64_t(5)},         {"points", int64_t(1000)},       {"enabled", false},
        {"name", std::string("head")}, {"gain", 0.5}, {"mode", std::string("fast")},
        {"position", std::vector<double>{1, 2, 3}}};
    auto value = [&](const std::string& n) -> const PropertyValue& { return values.at(n); };
    Params p;
    b.apply(p, value);
    CHECK(p.distance == 0.12f);
    CHECK(p.count == 5);
    CHECK(p.points == 1000u);
    CHECK_FALSE(p.enabled);
    CHECK(p.name == "head");
    CHECK(p.inner.gain == 0.5);
    CHECK(p.mode == Mode::Fast);
    CHECK(p.position == std::vector<double>{1, 2, 3});

    Params q;
    b.applyDynamic(q, value);
    CHECK(q.distance == 0.12f);  // dynamic
    CHECK(q.count == 3);         // not dynamic: unchanged
    CHECK(b.names() ==
          std::vector<std::string>{"distance", "count", "points", "enabled", "name", "gain", "mode", "position"});
}

TEST_CASE("params: a name bound twice and a negative value for an unsigned member are errors")
{
    ParamBindings<Params> b;
    b.bind("count", &Params::count);
    CHECK_THROWS_WITH(b.bind("count", &Params::count), "property 'count' is bound twice");
    ParamBindings<Params> u;
    u.bind("points", &Params::points);
    Params p;
    const PropertyValue minus(int64_t(-1));
    CHECK_THROWS_WITH(u.apply(p, [&](const std::string&) -> const PropertyValue& { return minus; }),
                      "property 'points': -1 is negative");
}

TEST_CASE("params: a part's bindings included into a struct that holds the part: declared and applied through it")
{
    ParamBindings<Inner> part;
    part.bind("gain", &Inner::gain).range(0, 1).description("the part's gain").dynamic();
    ParamBindings<Params> b;
    b.bind("count", &Params::count).range(1, 20);
    b.include(part, [](Params& p) -> Inner& { return p.inner; });
    Params defaults;
    defaults.inner.gain = 0.75;
    const Manifest m = declared(b, defaults);
    REQUIRE(m.properties.size() == 2);
    const PropertySpec* g = m.findProperty("gain");
    REQUIRE(g);
    CHECK(std::get<double>(*g->defaultValue) == 0.75);  // read from the holder's defaults, through the part
    CHECK(g->description == "the part's gain");
    CHECK(g->max == 1);
    CHECK(g->dynamic);
    const std::map<std::string, PropertyValue> values = {{"count", int64_t(4)}, {"gain", 0.5}};
    Params p;
    b.applyDynamic(p, [&](const std::string& n) -> const PropertyValue& { return values.at(n); });
    CHECK(p.inner.gain == 0.5);
    CHECK(p.count == 3);  // not dynamic
    CHECK(b.names() == std::vector<std::string>{"count", "gain"});
    // A part's name that the holder binds already is refused as any name bound twice.
    ParamBindings<Params> twice;
    twice.bind<double>("gain", [](Params& q) -> double& { return q.inner.gain; });
    CHECK_THROWS_WITH(twice.include(part, [](Params& q) -> Inner& { return q.inner; }), "property 'gain' is bound twice");
}
