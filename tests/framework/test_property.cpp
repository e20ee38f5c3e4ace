#include <smx/manifest.h>
#include <smx/property.h>

#include <smx/msg/types.h>

#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

using namespace smx;

namespace {

PropertySpec spec(PropertyType type, std::optional<double> lo = std::nullopt, std::optional<double> hi = std::nullopt,
                  std::string unit = "")
{
    PropertySpec s;
    s.name = "p";
    s.type = type;
    s.min = lo;
    s.max = hi;
    s.unit = std::move(unit);
    return s;
}

std::string errorOf(const PropertySpec& s, const std::string& text)
{
    try {
        parseValue(s, text);
    } catch (const PropertyError& e) {
        return e.what();
    }
    return "no error";
}

}  // namespace

TEST_CASE("property type names", "[property]")
{
    CHECK(typeName(PropertyType::Bool) == "bool");
    CHECK(typeName(PropertyType::Int) == "int");
    CHECK(typeName(PropertyType::Double) == "double");
    CHECK(typeName(PropertyType::String) == "string");
    CHECK(typeName(PropertyType::Enum) == "enum");
    CHECK(typeName(PropertyType::IntList) == "list of int");
    CHECK(typeName(PropertyType::DoubleList) == "list of double");
    CHECK(typeName(PropertyType::StringList) == "list of string");
}

TEST_CASE("values are formatted as YAML flow scalars", "[property]")
{
    CHECK(formatValue(true) == "true");
    CHECK(formatValue(int64_t(-42)) == "-42");
    CHECK(formatValue(10.0) == "10");
    CHECK(formatValue(0.1) == "0.1");
    CHECK(formatValue(0.001) == "0.001");
    CHECK(formatValue(1e-9) == "1e-09");
    CHECK(formatValue(std::string("map")) == "map");
    CHECK(formatValue(std::string("/a/b")) == "/a/b");
    CHECK(formatValue(std::string("")) == "\"\"");
    CHECK(formatValue(std::string("true")) == "\"true\"");
    CHECK(formatValue(std::string("12")) == "\"12\"");
    CHECK(formatValue(std::string("a b: c")) == "\"a b: c\"");
    CHECK(formatValue(std::vector<int64_t>{1, 2, 3}) == "[1, 2, 3]");
    CHECK(formatValue(std::vector<double>{0.5, 2}) == "[0.5, 2]");
    CHECK(formatValue(std::vector<std::string>{"a", "b c"}) == "[a, \"b c\"]");
    CHECK(formatValue(std::vector<int64_t>{}) == "[]");
}

TEST_CASE("formatted values parse back to the same value", "[property]")
{
    auto roundTrip = [](PropertyType t, const PropertyValue& v) { return parseValue(spec(t), formatValue(v)) == v; };
    CHECK(roundTrip(PropertyType::Double, 0.1));
    CHECK(roundTrip(PropertyType::Double, 1.0 / 3.0));
    CHECK(roundTrip(PropertyType::Double, 1e300));
    CHECK(roundTrip(PropertyType::String, std::string("true")));
    CHECK(roundTrip(PropertyType::String, std::string("say \"hi\"\n")));
    CHECK(roundTrip(PropertyType::StringList, std::vector<std::string>{"x", "", "1.5", "a,b"}));
    CHECK(roundTrip(PropertyType::DoubleList, std::vector<double>{-0.25, 7}));
}

TEST_CASE("int accepts only integral scalars", "[property]")
{
    auto s = spec(PropertyType::Int);
    CHECK(std::get<int64_t>(parseValue(s, "7")) == 7);
    CHECK(std::get<int64_t>(parseValue(s, "-3")) == -3);
    CHECK(std::get<int64_t>(parseValue(s, "0x10")) == 16);
    CHECK(std::get<int64_t>(parseValue(s, "1000000000000")) == 1000000000000);
    CHECK(errorOf(s, "1.5") == "expected int, got '1.5'");
    CHECK(errorOf(s, "abc") == "expected int, got 'abc'");
    CHECK(errorOf(s, "'7'") == "expected int, got string '7'");
    CHECK(errorOf(s, "[1]") == "expected int, got a list");
    CHECK(errorOf(s, "") == "expected int, got null");
    CHECK(errorOf(s, "99999999999999999999") == "expected int, got '99999999999999999999'");
}

TEST_CASE("double accepts ints and floats", "[property]")
{
    auto s = spec(PropertyType::Double);
    CHECK(std::get<double>(parseValue(s, "3")) == 3.0);
    CHECK(std::get<double>(parseValue(s, "2.5")) == 2.5);
    CHECK(std::get<double>(parseValue(s, "-1e3")) == -1000.0);
    CHECK(std::get<double>(parseValue(s, ".5")) == 0.5);
    CHECK(std::isinf(std::get<double>(parseValue(s, ".inf"))));
    CHECK(errorOf(s, "abc") == "expected double, got 'abc'");
    CHECK(errorOf(s, "{a: 1}") == "expected double, got a map");
    CHECK(errorOf(s, "true") == "expected double, got 'true'");
}

TEST_CASE("bool accepts YAML booleans", "[property]")
{
    auto s = spec(PropertyType::Bool);
    CHECK(std::get<bool>(parseValue(s, "true")) == true);
    CHECK(std::get<bool>(parseValue(s, "false")) == false);
    CHECK(std::get<bool>(parseValue(s, "True")) == true);
    CHECK(errorOf(s, "1") == "expected bool, got '1'");
    CHECK(errorOf(s, "maybe") == "expected bool, got 'maybe'");
}

TEST_CASE("string properties", "[property]")
{
    auto s = spec(PropertyType::String);
    CHECK(std::get<std::string>(parseValue(s, "map")) == "map");
    CHECK(std::get<std::string>(parseValue(s, "'12'")) == "12");
    CHECK(std::get<std::string>(parseValue(s, "12")) == "12");
    // From the command line, text that is not a YAML scalar is taken as it is.
    CHECK(std::get<std::string>(parseValue(s, "")) == "");
    CHECK(std::get<std::string>(parseValue(s, "a: b")) == "a: b");
    CHECK(errorOf(s, "") == "no error");
    CHECK_THROWS_AS(parseValue(s, YAML::Load("[a]")), PropertyError);
}

TEST_CASE("enum values must be one of the choices", "[property]")
{
    auto s = spec(PropertyType::Enum);
    s.choices = {"fast", "slow"};
    CHECK(std::get<std::string>(parseValue(s, "slow")) == "slow");
    CHECK(errorOf(s, "medium") == "expected one of fast, slow, got 'medium'");
}

TEST_CASE("lists must be sequences of the element type", "[property]")
{
    CHECK(std::get<std::vector<int64_t>>(parseValue(spec(PropertyType::IntList), "[1, 2, 3]")) ==
          std::vector<int64_t>{1, 2, 3});
    CHECK(std::get<std::vector<double>>(parseValue(spec(PropertyType::DoubleList), "[1, 2.5]")) ==
          std::vector<double>{1.0, 2.5});
    CHECK(std::get<std::vector<std::string>>(parseValue(spec(PropertyType::StringList), "[a, 'b']")) ==
          std::vector<std::string>{"a", "b"});
    CHECK(std::get<std::vector<int64_t>>(parseValue(spec(PropertyType::IntList), "[]")).empty());
    CHECK(errorOf(spec(PropertyType::IntList), "5") == "expected list of int, got '5'");
    CHECK(errorOf(spec(PropertyType::IntList), "[1, x]") == "element 1: expected int, got 'x'");
    CHECK(errorOf(spec(PropertyType::DoubleList, 0, 1), "[0.5, 2]") == "element 1: value 2 is out of range [0, 1]");
}

TEST_CASE("range violations name the value, the range and the unit", "[property]")
{
    auto rate = spec(PropertyType::Double, 0.001, 10000, "Hz");
    CHECK(errorOf(rate, "-5") == "value -5 is out of range [0.001, 10000] Hz");
    CHECK(errorOf(rate, "1e5") == "value 100000 is out of range [0.001, 10000] Hz");
    CHECK(errorOf(rate, ".nan") == "value .nan is out of range [0.001, 10000] Hz");
    CHECK(std::get<double>(parseValue(rate, "0.001")) == 0.001);
    CHECK(std::get<double>(parseValue(rate, "10000")) == 10000);
    CHECK(errorOf(spec(PropertyType::Int, 0, std::nullopt, "bytes"), "-1") == "value -1 is below the minimum 0 bytes");
    CHECK(errorOf(spec(PropertyType::Int, std::nullopt, 1e12), "1000000000001") ==
          "value 1000000000001 is above the maximum 1000000000000");
}

TEST_CASE("validate checks the stored type, range and choices", "[property]")
{
    auto s = spec(PropertyType::Double, 0, 1);
    CHECK_NOTHROW(validate(s, 0.5));
    CHECK_THROWS_WITH(validate(s, int64_t(1)), "expected double, got int 1");
    CHECK_THROWS_WITH(validate(s, 1.5), "value 1.5 is out of range [0, 1]");
    auto e = spec(PropertyType::Enum);
    e.choices = {"a"};
    CHECK_NOTHROW(validate(e, std::string("a")));
    CHECK_THROWS_AS(validate(e, std::string("b")), PropertyError);
}

TEST_CASE("propertyAs reads stored values", "[property]")
{
    CHECK(propertyAs<int>(PropertyValue(int64_t(5))) == 5);
    CHECK(propertyAs<double>(PropertyValue(2.5)) == 2.5);
    CHECK(propertyAs<std::string>(PropertyValue(std::string("x"))) == "x");
}

namespace {

struct Demo
{
    static void describe(ManifestBuilder& b)
    {
        b.description("A demo component");
        b.input<msg::Payload>("in").description("what comes in");
        b.input<msg::PointCloud>("cloud").optional().topic("/clouds");
        b.output<msg::Payload>("out");
        b.property("rate_hz", 10.0).unit("Hz").range(0.001, 100000).description("how often").dynamic();
        b.property("label", "hello");
        b.required<int>("size").min(1);
        b.enumeration("mode", "fast", {"fast", "slow"});
    }
};

Manifest demoManifest()
{
    Manifest m;
    m.type = "DemoThing";
    ManifestBuilder b(m);
    Demo::describe(b);
    return m;
}

}  // namespace

TEST_CASE("manifests are built from describe()", "[manifest]")
{
    Manifest m = demoManifest();
    CHECK(m.description == "A demo component");
    REQUIRE(m.inputs.size() == 2);
    REQUIRE(m.outputs.size() == 1);
    CHECK(m.findInput("in")->type == &msg::typeOf<msg::Payload>());
    CHECK(m.findInput("in")->input);
    CHECK(m.findInput("cloud")->required == false);
    CHECK(m.findInput("cloud")->defaultTopic == "/clouds");
    CHECK(m.findInput("out") == nullptr);
    CHECK(m.findOutput("out")->input == false);
    CHECK(m.findPort("out") == &m.outputs[0]);
    CHECK(m.findPort("cloud") == &m.inputs[1]);
    const PropertySpec* rate = m.findProperty("rate_hz");
    REQUIRE(rate);
    CHECK(rate->type == PropertyType::Double);
    CHECK(std::get<double>(*rate->defaultValue) == 10.0);
    CHECK(rate->dynamic);
    CHECK(m.findProperty("label")->type == PropertyType::String);
    CHECK(m.findProperty("size")->required());
    CHECK(m.findProperty("size")->type == PropertyType::Int);
    CHECK(m.findProperty("mode")->type == PropertyType::Enum);
    CHECK(m.findProperty("mode")->choices == std::vector<std::string>{"fast", "slow"});
    CHECK(m.findProperty("nope") == nullptr);
}

TEST_CASE("duplicate names in a manifest are programming errors", "[manifest]")
{
    Manifest m;
    m.type = "Dup";
    ManifestBuilder b(m);
    b.input<msg::Payload>("x");
    b.property("p", 1);
    CHECK_THROWS_AS(b.input<msg::Payload>("x"), std::logic_error);
    CHECK_THROWS_AS(b.output<msg::Payload>("x"), std::logic_error);
    CHECK_THROWS_AS(b.property("p", 2.0), std::logic_error);
    CHECK_THROWS_AS(b.required<double>("p"), std::logic_error);
    CHECK_THROWS_AS(b.enumeration("e", "c", {"a", "b"}), std::logic_error);
}

TEST_CASE("describeManifest lists ports, properties and a scenario snippet", "[manifest]")
{
    std::string text = describeManifest(demoManifest());
    INFO(text);
    CHECK(text.find("A demo component") != std::string::npos);
    CHECK(text.find("in (smx::msg::Payload, required): what comes in") != std::string::npos);
    CHECK(text.find("cloud (smx::msg::PointCloud, optional, default topic /clouds)") != std::string::npos);
    CHECK(text.find("out (smx::msg::Payload)") != std::string::npos);
    CHECK(text.find("rate_hz (double, default 10, unit Hz, range [0.001, 100000], dynamic): how often") !=
          std::string::npos);
    CHECK(text.find("size (int, required, range >= 1)") != std::string::npos);
    CHECK(text.find("mode (enum, default fast, choices fast|slow)") != std::string::npos);
    CHECK(text.find("- name: demothing\n  type: DemoThing\n  properties:\n") != std::string::npos);
    CHECK(text.find("    rate_hz: 10  # Hz, how often\n") != std::string::npos);
    CHECK(text.find("    size: ~  # required int\n") != std::string::npos);
    CHECK(text.find("  inputs:\n    in: /demothing/in\n    cloud: /clouds\n") != std::string::npos);
    CHECK(text.find("  outputs:\n    out: /demothing/out\n") != std::string::npos);
}
