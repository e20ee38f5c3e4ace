// The checker measured where the work cell has it (checker.h) against the renderer's ground truth, its
// absence and a wrong placement reported; the recognition model saved and loaded whole, its bad files named.
#include <smx/multiview/checker.h>
#include <smx/datasets/multiview.h>
#include <smx/multiview/model.h>

#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace smx::multiview;
using namespace smx::datasets;

TEST_CASE("checker: the patches measured at the checker's place agree with the renderer's own")
{
    const Rig rig = makeRig();
    const Sample s = renderSample(catalogue()[3], Lighting::Dark, 2, rig);
    for (int k = 0; k < 3; ++k) {
        const View& v = s.views[static_cast<size_t>(k)];
        REQUIRE(v.checker_seen);
        const CheckerMeasurement m = measureChecker(v.points, v.camera_pose, checkerPlacement(rig, k));
        INFO("camera " << k << ": " << m.reason);
        REQUIRE(m.found);
        float worst = 0;
        for (size_t p = 0; p < 24; ++p) {
            // The renderer's mean over every pixel of a patch; ours over its central 70 %: the same colour.
            worst = std::max(worst, (m.patches[p] - v.checker[p]).cwiseAbs().maxCoeff());
            CHECK(m.points[p] >= 6);
        }
        INFO("largest difference " << worst);
        CHECK(worst < 6);
        // The calibration from these patches is as good as from the renderer's.
        CHECK(calibrate(m.patches).residual < calibrate(v.checker).residual + 2);
    }
}

TEST_CASE("checker: none on the table, or looked for in the wrong place, is not found and says why")
{
    const Rig rig = makeRig();
    SampleOptions none;
    none.checker = false;
    const Sample s = renderSample(catalogue()[3], Lighting::Standard, 2, rig, none);
    const CheckerMeasurement bare = measureChecker(s.views[0].points, s.views[0].camera_pose, checkerPlacement(rig, 0));
    CHECK_FALSE(bare.found);
    CHECK_THAT(bare.reason, Catch::Contains("do not follow the checker's"));
    CheckerPlacement off_table = checkerPlacement(rig, 0);
    off_table.centre = {3.0f, 3.0f};
    const CheckerMeasurement away = measureChecker(s.views[0].points, s.views[0].camera_pose, off_table);
    CHECK_FALSE(away.found);
    CHECK_THAT(away.reason, Catch::Contains("24 of 24 patches with fewer than 6 points"));
    // The checker there, but configured turned round: its patches read in the wrong order.
    const Sample with = renderSample(catalogue()[3], Lighting::Standard, 2, rig);
    CheckerPlacement turned = checkerPlacement(rig, 0);
    turned.yaw += 3.14159265f;
    const CheckerMeasurement wrong = measureChecker(with.views[0].points, with.views[0].camera_pose, turned);
    CHECK_FALSE(wrong.found);
    CHECK_THAT(wrong.reason, Catch::Contains("do not follow the checker's"));
    CHECK(measureChecker(with.views[0].points, with.views[0].camera_pose, checkerPlacement(rig, 0)).found);
}

TEST_CASE("model: the forest, names and instances saved and loaded whole, bad files named")
{
    const Rig rig = makeRig();
    RecognitionModel m;
    std::vector<std::vector<float>> x;
    std::vector<int> y;
    std::vector<Description> tests;
    for (int o = 0; o < 3; ++o) {
        m.objects.push_back(catalogue()[static_cast<size_t>(o)].name);
        m.centres.push_back(objectCentre(catalogue()[static_cast<size_t>(o)]).cast<float>());
        for (int i = 0; i < 3; ++i) {
            const Sample s = renderSample(catalogue()[static_cast<size_t>(o)], Lighting::Standard, i, rig);
            const Description d = describeObject(viewInputs(s));
            REQUIRE(d.ok);
            x.push_back(d.signature.features(Cue::Combined));
            y.push_back(o);
            if (i == 0) m.instances.push_back({o, d.textlets, d.signature, s.pose.cast<float>()});
            if (i == 2) tests.push_back(d);
        }
    }
    m.forest.train(x, y);
    m.provenance = "test";
    const std::string file = (std::filesystem::temp_directory_path() / "smx_multiview_model_test.yml.gz").string();
    saveModel(file, m);
    const RecognitionModel back = loadModel(file);
    CHECK(back.objects == m.objects);
    CHECK(back.provenance == "test");
    REQUIRE(back.centres.size() == 3);
    CHECK(back.centres[2] == m.centres[2]);
    // The first box, 10 x 6 x 4 cm resting on z = 0 in its frame: its centre 2 cm up.
    CHECK(m.centres[0].isApprox(Eigen::Vector3f(0, 0, 0.02f), 1e-5f));
    CHECK(back.cue == Cue::Combined);
    CHECK(back.forest.treeCount() == 100);
    REQUIRE(back.instances.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        CHECK(back.instances[i].object == m.instances[i].object);
        REQUIRE(back.instances[i].textlets.size() == m.instances[i].textlets.size());
        CHECK(back.instances[i].textlets.back().position == m.instances[i].textlets.back().position);
        CHECK(back.instances[i].textlets.back().color == m.instances[i].textlets.back().color);
        CHECK(back.instances[i].signature.shape == m.instances[i].signature.shape);
        CHECK(back.instances[i].object_pose.isApprox(m.instances[i].object_pose));
    }
    for (const Description& d : tests) {
        const Prediction a = m.forest.predict(d.signature.features(Cue::Combined)),
                         b = back.forest.predict(d.signature.features(Cue::Combined));
        CHECK(a.label == b.label);
        CHECK(a.confidence == b.confidence);
    }
    // Bad files: missing, not a model, an instance naming an object that is not there.
    CHECK_THROWS_WITH(loadModel("/nonexistent/model.yml"), Catch::Contains("/nonexistent/model.yml: cannot be read"));
    const std::string other = (std::filesystem::temp_directory_path() / "smx_multiview_not_a_model.yml").string();
    m.forest.save(other);
    CHECK_THROWS_WITH(loadModel(other), Catch::Contains("not a multi-view model"));
    RecognitionModel wrong = std::move(m);
    wrong.instances[1].object = 7;
    saveModel(other, wrong);
    CHECK_THROWS_WITH(loadModel(other), Catch::Contains("instance 1: object 7 not among the 3 objects"));
    std::remove(file.c_str());
    std::remove(other.c_str());
}
