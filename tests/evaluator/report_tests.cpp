// Report writing: JSON fields, palette, pictures and the output folder.
#include <smx/evaluator/report.h>

#include <opencv2/imgcodecs.hpp>

#include <catch2/catch.hpp>

#include <fstream>
#include <set>
#include <unistd.h>

using namespace smx::evaluator;
namespace fs = std::filesystem;

namespace {

fs::path freshDir(const std::string& name)
{
    const fs::path dir = fs::temp_directory_path() / ("smx_evaluator_tests_" + std::to_string(::getpid())) / name;
    fs::remove_all(dir);
    return dir;
}

} // namespace

TEST_CASE("palette: label 0 is black, others deterministic and distinct")
{
    CHECK(paletteColour(0) == cv::Vec3b(0, 0, 0));
    CHECK(paletteColour(7) == paletteColour(7));
    std::set<std::tuple<int, int, int>> seen;
    for (Label l = 1; l <= 64; ++l) {
        const cv::Vec3b c = paletteColour(l);
        CHECK(c != cv::Vec3b(0, 0, 0));
        seen.insert({c[0], c[1], c[2]});
    }
    CHECK(seen.size() == 64);
}

TEST_CASE("pictures: colours, labels and the verified overlay")
{
    // 2 x 2 image: red, green, blue, white
    const std::vector<uint8_t> rgb = {255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255};
    const cv::Mat colours = colourImage(2, 2, rgb);
    REQUIRE(colours.rows == 2);
    REQUIRE(colours.cols == 2);
    CHECK(colours.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 255)); // BGR
    CHECK(colours.at<cv::Vec3b>(1, 0) == cv::Vec3b(255, 0, 0));

    const cv::Mat labels = labelImage(2, 2, {0, 1, 2, 1});
    const cv::Vec3b c1 = paletteColour(1);
    CHECK(labels.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 0));
    CHECK(labels.at<cv::Vec3b>(0, 1) == cv::Vec3b(c1[2], c1[1], c1[0]));
    CHECK(labels.at<cv::Vec3b>(1, 1) == labels.at<cv::Vec3b>(0, 1));
    CHECK(labels.at<cv::Vec3b>(1, 0) != labels.at<cv::Vec3b>(0, 1));

    // object 1 = points 1, 2, 3; verified = 0 (false positive), 1 (hit); 2, 3 missed
    const cv::Mat overlay = verifiedOverlay(2, 2, rgb, {0, 1, 1, 1}, {0, 1}, 1);
    CHECK(overlay.at<cv::Vec3b>(0, 0) == cv::Vec3b(0, 0, 230));  // red
    CHECK(overlay.at<cv::Vec3b>(0, 1) == cv::Vec3b(0, 220, 0));  // green
    CHECK(overlay.at<cv::Vec3b>(1, 0) == cv::Vec3b(230, 90, 0)); // blue

    CHECK_THROWS_AS(colourImage(2, 2, {1, 2, 3}), std::invalid_argument);
    CHECK_THROWS_AS(labelImage(3, 2, {0, 1}), std::invalid_argument);
    CHECK_THROWS_AS(verifiedOverlay(2, 2, rgb, {0, 1, 1, 1}, {4}, 1), std::out_of_range);
    CHECK(labelImage(0, 0, {}).empty());
}

TEST_CASE("JSON report carries the measures")
{
    SegmentationScores s = evaluateSegmentation({1, 1, 2, 2}, {3, 3, 3, 3});
    const nlohmann::json j = toJson(s);
    CHECK(j["wov"].get<double>() == Approx(0.5));
    CHECK(j["f_us"].get<double>() == Approx(1.0));
    CHECK(j["gt_region_count"] == 2);
    CHECK(j["defined"] == true);
    REQUIRE(j["regions"].size() == 2);
    CHECK(j["regions"][1]["segment_label"] == 3);

    PushRecord p;
    p.object_id = 4;
    p.pushes = 2;
    p.scores = evaluateVerifiedObject({0, 1, 1}, {1, 0});
    const nlohmann::json pj = toJson(p);
    CHECK(pj["pushes"] == 2);
    CHECK(pj["object_id"] == 4);
    CHECK(pj["coverage"].get<double>() == Approx(0.5));
    CHECK(pj["false_positive_ratio"].get<double>() == Approx(0.5));
}

TEST_CASE("report writer creates the folder and writes JSON and PNG")
{
    const fs::path dir = freshDir("nested") / "a" / "b";
    const ReportWriter w(dir);
    CHECK(fs::is_directory(dir));
    const fs::path json = w.writeJson("report.json", {{"wov", 0.75}});
    std::ifstream in(json);
    CHECK(nlohmann::json::parse(in)["wov"].get<double>() == Approx(0.75));

    const fs::path png = w.writeImage("labels.png", labelImage(3, 2, {0, 1, 2, 3, 4, 5}));
    const cv::Mat back = cv::imread(png.string());
    REQUIRE_FALSE(back.empty());
    CHECK(back.cols == 3);
    CHECK(back.rows == 2);
    CHECK(back.at<cv::Vec3b>(0, 1) == labelImage(3, 2, {0, 1, 2, 3, 4, 5}).at<cv::Vec3b>(0, 1));

    CHECK_THROWS_AS(w.writeImage("empty.png", cv::Mat()), std::runtime_error);
    ReportWriter again(dir); // an existing folder is fine
    CHECK(again.dir() == dir);
}

TEST_CASE("report writer names the folder it cannot create")
{
    const fs::path base = freshDir("blocked");
    fs::create_directories(base);
    const fs::path file = base / "not_a_folder";
    std::ofstream(file) << "x";
    CHECK_THROWS_WITH(ReportWriter(file), Catch::Contains(file.string()) && Catch::Contains("cannot create"));
    CHECK_THROWS_WITH(ReportWriter(file / "sub"), Catch::Contains((file / "sub").string()));
}

TEST_CASE("push curve: mean coverage and false-positive ratio per push count")
{
    auto record = [](uint32_t object, uint32_t pushes, double coverage, double fp) {
        PushRecord r;
        r.object_id = object;
        r.pushes = pushes;
        r.scores.coverage = coverage;
        r.scores.false_positive_ratio = fp;
        return r;
    };
    // push 1: coverage (0.6 + 0.8) / 2 = 0.7, fp (0 + 0.1) / 2 = 0.05; push 2: one object
    const auto curve = pushCurve({record(1, 2, 0.9, 0.02), record(1, 1, 0.6, 0.0), record(2, 1, 0.8, 0.1)});
    REQUIRE(curve.size() == 2);
    CHECK(curve[0].pushes == 1);
    CHECK(curve[0].objects == 2);
    CHECK(curve[0].mean_coverage == Approx(0.7));
    CHECK(curve[0].mean_false_positive_ratio == Approx(0.05));
    CHECK(curve[1].pushes == 2);
    CHECK(curve[1].mean_coverage == Approx(0.9));
    CHECK(pushCurve({}).empty());
    CHECK(toJson(curve)[1]["mean_false_positive_ratio"].get<double>() == Approx(0.02));
}
