// Section III-A on the simulated work cell: a sample's three views give one object's textlets; a missing
// view, a view without the object and one without a checker are reported, not fatal; the same object in
// two poses is closer to itself than to its look-alikes.
#include <smx/datasets/multiview.h>
#include <smx/multiview/instance_pose.h>
#include <smx/multiview/recognizer.h>

#include <catch2/catch.hpp>

using namespace smx::multiview;
using namespace smx::datasets;

TEST_CASE("recognizer: three views of a box merge into one object, calibrated")
{
    const Rig rig = makeRig();
    const Sample s = renderSample(catalogue()[0], Lighting::Dark, 2, rig);
    const Description d = describeObject(viewInputs(s));
    REQUIRE(d.ok);
    REQUIRE(d.views.size() == 3);
    for (const ViewReport& r : d.views) {
        INFO(r.message);
        CHECK(r.state == ViewState::Ok);
        CHECK(r.object_points > 500);
        CHECK(r.textlets > 20);
        CHECK(r.calibration_residual >= 0);
    }
    // The merged object sits where the sample put it, on the table.
    INFO("centroid " << d.centroid.transpose() << ", pose " << s.pose.translation().transpose());
    CHECK((d.centroid.head<2>() - s.pose.translation().head<2>().cast<float>()).norm() < 0.02f);
    for (const Textlet& t : d.textlets)
        CHECK(t.position.z() > 0.003f);
}

TEST_CASE("recognizer: a missing view, an empty workspace and no checker are reported")
{
    const Rig rig = makeRig();
    SampleOptions no_checker;
    no_checker.checker = false;
    std::vector<ViewInput> in = viewInputs(renderSample(catalogue()[3], Lighting::Standard, 0, rig, no_checker));
    in[1].points.clear(); // camera 1 gone
    // Camera 2 sees only the table: its points far from the table top dropped.
    std::vector<ColoredPoint> table;
    for (const ColoredPoint& q : in[2].points)
        if ((in[2].camera_pose * q.position).z() < 0.004f) table.push_back(q);
    in[2].points = table;
    const Description d = describeObject(in);
    REQUIRE(d.views.size() == 3);
    CHECK(d.views[0].state == ViewState::NoChecker);
    CHECK_THAT(d.views[0].message, Catch::Contains("colour checker not found"));
    CHECK(d.views[1].state == ViewState::Missing);
    CHECK(d.views[2].state == ViewState::NoObject);
    CHECK_THAT(d.views[2].message, Catch::Contains("no object"));
    CHECK(d.ok); // view 0 alone still describes it
    in[0].points.clear();
    const Description none = describeObject(in);
    CHECK_FALSE(none.ok);
    CHECK_THAT(none.error, Catch::Contains("0 textlets from 3 views") && Catch::Contains("camera missing"));
}

TEST_CASE("recognizer: an object in two poses is closer to itself than to its look-alikes")
{
    const Rig rig = makeRig();
    const auto describe = [&](int object, int index) {
        const Description d = describeObject(viewInputs(renderSample(catalogue()[static_cast<size_t>(object)], Lighting::Standard, index, rig)));
        REQUIRE(d.ok);
        return d.signature;
    };
    const Signature red = describe(0, 0), red_again = describe(0, 5), green = describe(1, 0), taller_red = describe(4, 0);
    INFO("colour L1: itself " << l1Distance(red.color, red_again.color) << ", green " << l1Distance(red.color, green.color));
    CHECK(l1Distance(red.color, red_again.color) < 0.5f * l1Distance(red.color, green.color));
    INFO("shape L1: itself " << l1Distance(red.shape, red_again.shape) << ", 1 cm taller " << l1Distance(red.shape, taller_red.shape));
    CHECK(l1Distance(red.shape, red_again.shape) < l1Distance(red.shape, taller_red.shape));
}

TEST_CASE("recognizer: the pose from the nearest training instance")
{
    const Rig rig = makeRig();
    // The L block (asymmetric): three training poses, one test pose under another light.
    int l_block = -1;
    for (const CatalogueObject& o : catalogue())
        if (o.name == "L block green") l_block = o.id;
    REQUIRE(l_block >= 0);
    std::vector<Instance> instances;
    std::vector<Sample> training;
    for (int i = 0; i < 3; ++i) {
        training.push_back(renderSample(catalogue()[static_cast<size_t>(l_block)], Lighting::Standard, i, rig));
        const Description d = describeObject(viewInputs(training.back()));
        REQUIRE(d.ok);
        instances.push_back({l_block, d.textlets, d.signature});
    }
    const Sample test = renderSample(catalogue()[static_cast<size_t>(l_block)], Lighting::Bright, 4, rig);
    const Description seen = describeObject(viewInputs(test));
    REQUIRE(seen.ok);
    const InstancePose r = estimateInstancePose(instances, l_block, seen);
    INFO(r.error);
    REQUIRE(r.ok);
    // The truth: the instance's object frame to the test's, both known to the dataset.
    const Eigen::Isometry3f truth = (test.pose * training[static_cast<size_t>(r.instance)].pose.inverse()).cast<float>();
    const Eigen::Isometry3f err = truth.inverse() * r.pose;
    const float angle = Eigen::AngleAxisf(err.linear()).angle() * 180 / 3.14159265f;
    // The error at the object (its frame's origin is on the table under it).
    const Eigen::Vector3f at = training[static_cast<size_t>(r.instance)].pose.translation().cast<float>();
    const float offset = (r.pose * at - truth * at).norm();
    INFO("instance " << r.instance << ", " << angle << " deg, " << 1000 * offset << " mm, inliers " << r.inlier_fraction << ", "
                     << r.seconds << " s");
    CHECK(angle < 10);
    CHECK(offset < 0.01f);
    CHECK(r.inlier_fraction > 0.5f);
    CHECK_FALSE(estimateInstancePose(instances, 99, seen).ok);
    CHECK_THAT(estimateInstancePose(instances, 99, seen).error, Catch::Contains("no training instance of object 99"));
}
