#include <smx/simulator/scene.h>
#include <smx/simulator/world.h>

#include <catch2/catch.hpp>

#include "scene_path.h"

#include <filesystem>

using namespace smx::simulator;
using smx::test::scenePath;

namespace {
std::string errorOf(const std::string& yaml)
{
    try {
        parseScene(yaml, "bad.yaml");
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

// The error of `yaml` names the file and `line`, the key and what is wrong with it.
void checkErrorNames(const std::string& yaml, int line, const std::string& key, const std::string& what)
{
    CHECK_THAT(errorOf(yaml), Catch::StartsWith("bad.yaml:" + std::to_string(line) + ":") && Catch::Contains(key) &&
                                  Catch::Contains(what));
}
} // namespace

TEST_CASE("every scene in config/scenes loads", "[scene]")
{
    int count = 0;
    for (const auto& entry : std::filesystem::directory_iterator(SMX_SCENES_DIR)) {
        if (entry.path().extension() != ".yaml") continue;
        INFO(entry.path());
        const Scene s = loadScene(entry.path().string());
        CHECK(!s.objects.empty());
        CHECK(!s.name.empty());
        ++count;
    }
    CHECK(count >= 8);
}

TEST_CASE("a compound scene keeps shapes, local poses, colours, mass and friction", "[scene]")
{
    const Scene s = loadScene(scenePath("step"));
    REQUIRE(s.objects.size() == 1);
    const Object& o = s.objects[0];
    CHECK(o.id == 1);
    CHECK(o.mass == Approx(0.4));
    CHECK(o.friction == Approx(0.6));
    REQUIRE(o.shapes.size() == 2);
    CHECK(o.shapes[1].type == ShapeType::Box);
    CHECK(o.shapes[1].pose.position.y() == Approx(0.03));
    CHECK(o.shapes[1].pose.position.z() == Approx(0.075));
    CHECK(o.shapes[0].color == Color{190, 150, 100}); // the object's colour is the shapes' default
    CHECK(s.table.topZ() == Approx(0.0));

    const Scene mug = loadScene(scenePath("mug"));
    CHECK(mug.objects[0].shapes[0].type == ShapeType::Cylinder);
    CHECK(mug.objects[0].shapes[0].radius == Approx(0.04));
    const size_t clutter = loadScene(scenePath("clutter")).objects.size();
    CHECK(clutter >= 6);
    CHECK(clutter <= 8);
}

TEST_CASE("bad scene files name file, line and key", "[scene]")
{
    SECTION("a missing file")
    {
        CHECK_THROWS_WITH(loadScene("/nonexistent/scene.yaml"), Catch::Contains("/nonexistent/scene.yaml"));
    }
    SECTION("a YAML syntax error")
    {
        const std::string e = errorOf("objects:\n  - id: 1\n    shapes: [ {type: box\n");
        CHECK_THAT(e, Catch::StartsWith("bad.yaml:") && Catch::Contains("syntax"));
    }
    SECTION("an unknown shape type")
    {
        checkErrorNames("objects:\n  - id: 1\n    shapes:\n      - {type: cone, radius: 0.1}\n", 4,
                        "objects[0].shapes[0].type", "cone");
    }
    SECTION("a size of the wrong length")
    {
        checkErrorNames("objects:\n  - shapes:\n      - type: box\n        size: [0.1, 0.1]\n", 4,
                        "objects[0].shapes[0].size", "3 numbers");
    }
    SECTION("a negative mass")
    {
        checkErrorNames("objects:\n  - mass: -1\n    shapes: [{type: sphere, radius: 0.1}]\n", 2, "objects[0].mass",
                        "range");
    }
    SECTION("a misspelt key")
    {
        checkErrorNames("objects:\n  - frction: 0.5\n    shapes: [{type: sphere, radius: 0.1}]\n", 2,
                        "objects[0].frction", "unknown key");
    }
    SECTION("a number that is not one")
    {
        checkErrorNames("table: {friction: lots}\nobjects: []\n", 1, "table.friction", "lots");
    }
    SECTION("missing shapes and duplicate ids")
    {
        CHECK_THAT(errorOf("objects:\n  - id: 3\n"),
                   Catch::Contains("objects[0].shapes") && Catch::Contains("missing"));
        checkErrorNames("objects:\n  - {id: 2, shapes: [{type: sphere, radius: 0.1}]}\n"
                        "  - {id: 2, shapes: [{type: sphere, radius: 0.1}]}\n",
                        3, "objects[1].id", "duplicate");
    }
    SECTION("a texture of an unknown type or without a map")
    {
        checkErrorNames("objects:\n  - shapes:\n      - type: box\n        size: [0.1, 0.1, 0.1]\n"
                        "        texture: {type: plaid}\n",
                        5, "objects[0].shapes[0].texture.type", "plaid");
        checkErrorNames("objects:\n  - texture: checker\n    shapes: [{type: sphere, radius: 0.1}]\n", 2,
                        "objects[0].texture", "expected a map");
        CHECK_THAT(
            errorOf("objects:\n  - texture: {type: stripes, period: 0}\n    shapes: [{type: sphere, radius: 0.1}]\n"),
            Catch::Contains("objects[0].texture.period") && Catch::Contains("range"));
    }
    SECTION("no objects key")
    {
        CHECK_THAT(errorOf("name: x\n"), Catch::Contains("key 'objects'"));
    }
}

TEST_CASE("the random scene generator is deterministic per seed", "[scene]")
{
    const Scene a = randomScene(7), b = randomScene(7), c = randomScene(8);
    REQUIRE(a.objects.size() == b.objects.size());
    CHECK(a.objects.size() >= 3);
    for (size_t i = 0; i < a.objects.size(); ++i) {
        CHECK(a.objects[i].pose.position == b.objects[i].pose.position);
        CHECK(a.objects[i].shapes.size() == b.objects[i].shapes.size());
    }
    bool differs = a.objects.size() != c.objects.size();
    for (size_t i = 0; !differs && i < a.objects.size(); ++i)
        differs = a.objects[i].pose.position != c.objects[i].pose.position;
    CHECK(differs);
    RandomSceneOptions o;
    o.minObjects = o.maxObjects = 6;
    CHECK(randomScene(3, o).objects.size() == 6);
}

TEST_CASE("random scenes settle without objects falling over or off", "[scene][world]")
{
    for (uint64_t seed = 1; seed <= 5; ++seed) {
        INFO("seed " << seed);
        World w(randomScene(seed));
        CHECK(w.settle(5.0).settled);
        for (const Object& o : w.scene().objects)
            CHECK((w.pose(o.id).position - o.pose.position).norm() < 0.03);
    }
}

TEST_CASE("textures: per object as the default of its shapes, per shape, and on the table", "[scene]")
{
    const Scene s = parseScene("table: {texture: {type: stripes, color: [10, 20, 30], period: 0.05}}\n"
                               "objects:\n"
                               "  - texture: {type: checker, color: [1, 2, 3]}\n"
                               "    shapes:\n"
                               "      - {type: box, size: [0.1, 0.1, 0.1]}\n"
                               "      - {type: sphere, radius: 0.05, texture: {type: stripes, period: 0.01}}\n"
                               "      - {type: sphere, radius: 0.05}\n");
    CHECK(s.table.texture.type == Texture::Type::Stripes);
    CHECK(s.table.texture.period == Approx(0.05));
    CHECK(s.table.texture.color == Color{10, 20, 30});
    const auto& shapes = s.objects.at(0).shapes;
    CHECK(shapes[0].texture.type == Texture::Type::Checker);
    CHECK(shapes[0].texture.color == Color{1, 2, 3});
    CHECK(shapes[0].texture.period == Approx(0.02)); // the default
    CHECK(shapes[1].texture.type == Texture::Type::Stripes);
    CHECK(shapes[1].texture.color == Color{255, 255, 255});
    CHECK(shapes[2].texture.type == Texture::Type::Checker);
    // Checker squares alternate along every axis; stripes only along x.
    const Texture& c = shapes[0].texture;
    CHECK(c.second({0, 0, 0}) != c.second({0.02, 0, 0}));
    CHECK(c.second({0, 0, 0}) != c.second({0, 0.02, 0}));
    CHECK(c.second({0, 0, 0}) == c.second({0.02, 0.02, 0}));
    const Texture& st = shapes[1].texture;
    CHECK(st.second({0, 0, 0}) != st.second({0.01, 0, 0}));
    CHECK(st.second({0, 0, 0}) == st.second({0, 0.37, 0.11}));
}
