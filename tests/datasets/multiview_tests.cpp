// Section IV-A, simulated: 40 objects in pairs, three cameras that all see the object and their checker,
// the lighting conditions, reproducible samples.
#include <smx/datasets/multiview.h>

#include <catch2/catch.hpp>

#include <map>
#include <set>

using namespace smx::multiview;
using namespace smx::datasets;

TEST_CASE("dataset: 40 objects in pairs of the same shape and of the same colour")
{
    const auto& c = catalogue();
    REQUIRE(c.size() == 40);
    std::set<std::string> names;
    std::map<std::string, std::set<smx::simulator::Color>> colours_of_group;
    for (size_t i = 0; i < c.size(); ++i) {
        CHECK(c[i].id == static_cast<int>(i));
        REQUIRE_FALSE(c[i].shapes.empty());
        names.insert(c[i].name);
        colours_of_group[c[i].group].insert(c[i].shapes[0].color);
    }
    CHECK(names.size() == 40);
    // Section IV-A: "objects with the same shape and different appearances and vice versa".
    int same_shape = 0, same_colour = 0;
    for (const auto& [group, colours] : colours_of_group)
        same_shape += colours.size() >= 2 ? 1 : 0;
    for (size_t i = 0; i < c.size(); ++i)
        for (size_t j = 0; j < c.size(); ++j)
            if (c[i].group != c[j].group && c[i].shapes[0].color == c[j].shapes[0].color &&
                c[i].name.substr(0, 3) == c[j].name.substr(0, 3)) { // the same kind of thing, a little other
                ++same_colour;
                break;
            }
    INFO(same_shape << " shapes in several colours, " << same_colour << " objects with a look-alike of their colour");
    CHECK(same_shape >= 10);
    CHECK(same_colour >= 8);
}

TEST_CASE("dataset: three cameras see the object and their checker, the lighting shows in the colours")
{
    const Rig rig = makeRig();
    const CatalogueObject& o = catalogue()[0];
    const Sample standard = renderSample(o, Lighting::Standard, 0, rig), dark = renderSample(o, Lighting::Dark, 0, rig);
    for (int k = 0; k < 3; ++k) {
        const View& v = standard.views[static_cast<size_t>(k)];
        INFO("camera " << k << ": " << v.points.size() << " points, " << v.object_pixels << " of the object");
        CHECK(v.object_pixels > 500);
        CHECK(v.checker_seen);
        CHECK(v.checker[kCheckerWhite].mean() > v.checker[kCheckerBlack].mean() + 100);
        CHECK(dark.views[static_cast<size_t>(k)].checker[kCheckerWhite].mean() < 0.7f * v.checker[kCheckerWhite].mean());
        // The camera's pose: the table centre ahead of it, 0.9 m or so away.
        const Eigen::Vector3f centre = v.camera_pose.inverse() * Eigen::Vector3f(0, 0, 0.03f);
        CHECK(centre.z() > 0.8f);
        CHECK(centre.z() < 1.0f);
    }
    const Sample again = renderSample(o, Lighting::Standard, 0, rig);
    CHECK(again.views[1].points.size() == standard.views[1].points.size());
    CHECK(again.views[1].points[100].position == standard.views[1].points[100].position);
    CHECK(again.pose.isApprox(standard.pose));
    CHECK_FALSE(renderSample(o, Lighting::Standard, 1, rig).pose.isApprox(standard.pose));
    SampleOptions none;
    none.checker = false;
    CHECK_FALSE(renderSample(o, Lighting::Standard, 0, rig, none).views[0].checker_seen);
}
