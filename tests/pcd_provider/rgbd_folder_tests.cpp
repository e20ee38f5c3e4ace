// smx_pcd_provider' TUM-RGB-D-style folders: back-projection, rgb.txt/depth.txt association, the rgb/ depth/
// fallback, camera.txt, and every error. Folders are written at test time (small PNGs from OpenCV).
#include <smx/pcd_provider/rgbd_folder.h>

#include "../support/temp_dir.h"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace smx::pcd_provider;
using Catch::Contains;

namespace {

// The folders' files: text from the shared TempDir, images written with OpenCV.
struct RgbdDir : smx::test::TempDir
{
    RgbdDir() : smx::test::TempDir("smx_rgbd_tests") {}
    std::string image(const std::string& name, const cv::Mat& m) const
    {
        fs::create_directories((path / name).parent_path());
        REQUIRE(cv::imwrite(file(name), m));
        return file(name);
    }
};

// 4x3 BGR: b = 10 u, g = 10 v + 1, r = 200.
cv::Mat colour(int w = 4, int h = 3)
{
    cv::Mat m(h, w, CV_8UC3);
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
            m.at<cv::Vec3b>(v, u) = cv::Vec3b(uint8_t(10 * u), uint8_t(10 * v + 1), 200);
    return m;
}

// 16-bit depth 1000 (1 + u), i.e. z = 1 + u m at depth_scale 1000; pixel (2, 1) has no depth.
cv::Mat depth(int w = 4, int h = 3)
{
    cv::Mat m(h, w, CV_16UC1);
    for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u)
            m.at<uint16_t>(v, u) = uint16_t(1000 * (1 + u));
    m.at<uint16_t>(1, 2) = 0;
    return m;
}

RgbdFrame pair(const RgbdDir& d, const cv::Mat& c, const cv::Mat& z)
{
    return {"p", 0, d.image("rgb/p.png", c), d.image("depth/p.png", z)};
}

std::string stamps(const std::vector<RgbdFrame>& frames)
{
    std::string s;
    for (const auto& f : frames)
        s += fs::path(f.rgb_path).stem().string() + "<-" + f.name + " ";
    return s;
}

} // namespace

TEST_CASE("rgbd folder: a colour/depth pair back-projects exactly through the pinhole model")
{
    RgbdDir d;
    RgbdIntrinsics k;
    k.fx = 2, k.fy = 4, k.cx = 1.5, k.cy = 1, k.depth_scale = 1000;
    RgbdCloud out;
    loadRgbdFrame(pair(d, colour(), depth()), k, out);
    REQUIRE(out.width == 4);
    REQUIRE(out.height == 3);
    REQUIRE(out.xyz.size() == 36);
    REQUIRE(out.rgb.size() == 36);
    for (int v = 0; v < 3; ++v)
        for (int u = 0; u < 4; ++u) {
            const size_t i = 3 * size_t(v * 4 + u);
            CAPTURE(u, v);
            CHECK(int(out.rgb[i]) == 200);
            CHECK(int(out.rgb[i + 1]) == 10 * v + 1);
            CHECK(int(out.rgb[i + 2]) == 10 * u);
            if (u == 2 && v == 1) {
                CHECK(std::isnan(out.xyz[i]));
                CHECK(std::isnan(out.xyz[i + 1]));
                CHECK(std::isnan(out.xyz[i + 2]));
                continue;
            }
            const float z = float(1 + u); // all values below are exact in binary
            CHECK(out.xyz[i] == (float(u) - 1.5f) * z / 2);
            CHECK(out.xyz[i + 1] == (float(v) - 1.0f) * z / 4);
            CHECK(out.xyz[i + 2] == z);
        }
    // Pixel (3, 2): z = 4, x = 1.5 * 4 / 2, y = 1 * 4 / 4; pixel (0, 0): z = 1, x = -0.75, y = -0.25.
    CHECK(out.xyz[33] == 3.0f);
    CHECK(out.xyz[34] == 1.0f);
    CHECK(out.xyz[35] == 4.0f);
    CHECK(out.xyz[0] == -0.75f);
    CHECK(out.xyz[1] == -0.25f);
    CHECK(out.xyz[2] == 1.0f);
}

TEST_CASE("rgbd folder: the default intrinsics are TUM's and grey and BGRA colour images load")
{
    const RgbdIntrinsics k;
    CHECK(k.fx == 525.0);
    CHECK(k.fy == 525.0);
    CHECK(k.cx == 319.5);
    CHECK(k.cy == 239.5);
    CHECK(k.depth_scale == 5000.0);
    RgbdDir d;
    cv::Mat z(3, 4, CV_16UC1, cv::Scalar(5000)); // 1 m at TUM's scale
    RgbdCloud out;
    loadRgbdFrame(pair(d, cv::Mat(3, 4, CV_8UC1, cv::Scalar(77)), z), k, out);
    CHECK(out.xyz[2] == 1.0f);
    CHECK(out.xyz[0] == float((0 - 319.5) * 1.0 / 525.0));
    CHECK(out.xyz[1] == float((0 - 239.5) * 1.0 / 525.0));
    CHECK(int(out.rgb[0]) == 77);
    CHECK(int(out.rgb[1]) == 77);
    CHECK(int(out.rgb[2]) == 77);
    loadRgbdFrame(pair(d, cv::Mat(3, 4, CV_8UC4, cv::Scalar(1, 2, 3, 4)), z), k, out);
    CHECK(int(out.rgb[0]) == 3);
    CHECK(int(out.rgb[1]) == 2);
    CHECK(int(out.rgb[2]) == 1);
}

TEST_CASE("rgbd folder: rgb.txt and depth.txt associate as TUM's associate.py, in depth time order")
{
    RgbdDir d;
    for (const char* n : {"1.000", "1.033", "1.066", "1.100", "2.000", "3.004", "3.015"})
        d.text(std::string("rgb/") + n + ".png", "");
    for (const char* n : {"1.010", "1.040", "1.500", "1.090", "3.000", "3.005"})
        d.text(std::string("depth/") + n + ".png", "");
    d.text("rgb.txt", "# color images\n# timestamp filename\n1.000 rgb/1.000.png\n1.033 rgb/1.033.png\n"
                      "\n1.066 rgb/1.066.png\n1.100 rgb/1.100.png\n2.000 rgb/2.000.png\n3.015 rgb/3.015.png\n"
                      "3.004 rgb/3.004.png\n");
    // Out of time order; 1.500 has no colour frame within 0.02 s. 3.005 takes 3.004 (closest pair first),
    // so 3.000 gets 3.015, not its nearest 3.004.
    d.text("depth.txt", "# depth maps\n1.090 depth/1.090.png\n1.500 depth/1.500.png\n  # indented comment\n"
                        "1.010\tdepth/1.010.png\n3.005 depth/3.005.png\n3.000 depth/3.000.png\n"
                        "1.040 depth/1.040.png\n");
    REQUIRE(isRgbdFolder(d.path.string()));
    const auto frames = listRgbdFolder(d.path.string());
    CHECK(stamps(frames) == "1.000<-1.010 1.033<-1.040 1.100<-1.090 3.015<-3.000 3.004<-3.005 ");
    REQUIRE(frames.size() == 5);
    CHECK(frames[0].stamp == 1.010);
    CHECK(frames[4].stamp == 3.005);
    CHECK(frames[0].rgb_path == d.file("rgb/1.000.png"));
    CHECK(frames[0].depth_path == d.file("depth/1.010.png"));
    // A tighter max_difference (strictly below, as associate.py): only 1.040-1.033 and 3.005-3.004.
    CHECK(stamps(listRgbdFolder(d.path.string(), 0.008)) == "1.033<-1.040 3.004<-3.005 ");
}

TEST_CASE("rgbd folder: without rgb.txt and depth.txt, rgb/ and depth/ PNGs pair by equal file name")
{
    RgbdDir d;
    d.image("rgb/b.png", colour());
    d.image("rgb/a.png", colour());
    d.image("rgb/d.png", colour());
    d.image("depth/c.png", depth());
    d.image("depth/b.png", depth());
    d.image("depth/a.png", depth());
    d.text("depth/a.txt", "not a png");
    REQUIRE(isRgbdFolder(d.path.string()));
    const auto frames = listRgbdFolder(d.path.string());
    REQUIRE(frames.size() == 2);
    CHECK(frames[0].name == "a");
    CHECK(frames[0].stamp == 0);
    CHECK(frames[0].rgb_path == d.file("rgb/a.png"));
    CHECK(frames[0].depth_path == d.file("depth/a.png"));
    CHECK(frames[1].name == "b");
    CHECK(frames[1].stamp == 1);
    RgbdCloud out;
    loadRgbdFrame(frames[1], RgbdIntrinsics{}, out);
    CHECK(out.width == 4);
    CHECK(out.height == 3);
}

TEST_CASE("rgbd folder: isRgbdFolder tells RGB-D folders from files, PCD folders and missing paths")
{
    RgbdDir d;
    CHECK_FALSE(isRgbdFolder(d.path.string()));
    CHECK_FALSE(isRgbdFolder(d.file("missing")));
    d.text("a.pcd", "");
    CHECK_FALSE(isRgbdFolder(d.file("a.pcd")));
    fs::create_directories(d.path / "rgb");
    CHECK_FALSE(isRgbdFolder(d.path.string()));
    fs::create_directories(d.path / "depth");
    CHECK(isRgbdFolder(d.path.string()));
    RgbdDir t;
    t.text("depth.txt", "");
    CHECK(isRgbdFolder(t.path.string()));
}

TEST_CASE("rgbd folder: camera.txt overrides the intrinsics it names")
{
    RgbdDir d;
    CHECK(readRgbdIntrinsics(d.path.string()).fx == 525.0);
    d.text("camera.txt", "# TUM freiburg1\nfx 517.3\nfy 516.5\ncx 318.6\ncy 255.3\n");
    auto k = readRgbdIntrinsics(d.path.string());
    CHECK(k.fx == 517.3);
    CHECK(k.fy == 516.5);
    CHECK(k.cx == 318.6);
    CHECK(k.cy == 255.3);
    CHECK(k.depth_scale == 5000.0);
    d.text("camera.txt", "depth_scale 1000\n");
    k = readRgbdIntrinsics(d.path.string());
    CHECK(k.depth_scale == 1000.0);
    CHECK(k.fx == 525.0);
}

TEST_CASE("rgbd folder: a malformed camera.txt throws naming file and line")
{
    RgbdDir d;
    const std::string cam = d.file("camera.txt");
    d.text("camera.txt", "fx 500\n# c\nf 500\n");
    CHECK_THROWS_WITH(readRgbdIntrinsics(d.path.string()), Contains(cam + ":3: unknown key 'f'"));
    d.text("camera.txt", "fx five\n");
    CHECK_THROWS_WITH(readRgbdIntrinsics(d.path.string()), Contains(cam + ":1: fx 'five' is not a number"));
    d.text("camera.txt", "\nfy 0\n");
    CHECK_THROWS_WITH(readRgbdIntrinsics(d.path.string()), Contains(cam + ":2: fy must be > 0"));
    d.text("camera.txt", "depth_scale -5000\n");
    CHECK_THROWS_WITH(readRgbdIntrinsics(d.path.string()), Contains(cam + ":1: depth_scale must be > 0"));
    d.text("camera.txt", "cx 1 2\n");
    CHECK_THROWS_WITH(readRgbdIntrinsics(d.path.string()), Contains(cam + ":1: expected 'key value', got 3 fields"));
}

TEST_CASE("rgbd folder: a missing or non-RGB-D folder and a bad max_difference throw naming the folder")
{
    RgbdDir d;
    const std::string f = d.path.string();
    CHECK_THROWS_WITH(listRgbdFolder(d.file("missing")), Contains("'" + d.file("missing") + "' does not exist"));
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains("'" + f + "' is not an RGB-D folder"));
    CHECK_THROWS_WITH(listRgbdFolder(f, 0), Contains(f) && Contains("max_difference 0 s must be > 0"));
    CHECK_THROWS_WITH(listRgbdFolder(f, -1), Contains("must be > 0"));
    d.text("rgb.txt", "");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains("'" + f + "' has rgb.txt but no depth.txt"));
    fs::remove(d.file("rgb.txt"));
    d.text("depth.txt", "");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains("'" + f + "' has depth.txt but no rgb.txt"));
}

TEST_CASE("rgbd folder: malformed lines and missing listed files throw naming file and line")
{
    RgbdDir d;
    const std::string f = d.path.string(), rgbTxt = d.file("rgb.txt"), depthTxt = d.file("depth.txt");
    d.text("rgb/1.png", "");
    d.text("depth/1.png", "");
    d.text("depth.txt", "1 depth/1.png\n");
    d.text("rgb.txt", "# c\n1 rgb/1.png\n1.1\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains(rgbTxt + ":3: expected 'timestamp filename', got 1 fields"));
    d.text("rgb.txt", "1 rgb/1.png x\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains(rgbTxt + ":1: expected 'timestamp filename', got 3 fields"));
    d.text("rgb.txt", "1 rgb/1.png\n");
    d.text("depth.txt", "\n1x depth/1.png\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains(depthTxt + ":2: timestamp '1x' is not a number"));
    d.text("depth.txt", "1 depth/1.png\n2 depth/2.png\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains(depthTxt + ":2: '" + d.file("depth/2.png") + "' does not exist"));
    d.text("depth.txt", "1 depth/1.png\n");
    d.text("rgb.txt", "1 rgb/missing.png\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains(rgbTxt + ":1: '" + d.file("rgb/missing.png") + "' does not exist"));
}

TEST_CASE("rgbd folder: a folder without any pair throws naming it")
{
    RgbdDir d;
    const std::string f = d.path.string();
    d.text("rgb/1.png", "");
    d.text("depth/2.png", "");
    d.text("rgb.txt", "1 rgb/1.png\n");
    d.text("depth.txt", "1.02 depth/2.png\n"); // 0.02 s apart: not below max_difference
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains("'" + f +
                                                  "': no depth frame of depth.txt (1) has a colour frame "
                                                  "of rgb.txt (1) within 0.02 s"));
    d.text("rgb.txt", "# only comments\n");
    d.text("depth.txt", "\n");
    CHECK_THROWS_WITH(listRgbdFolder(f), Contains("no depth frame of depth.txt (0) has a colour frame of rgb.txt (0)"));
    RgbdDir s;
    s.text("rgb/1.png", "");
    s.text("depth/2.png", "");
    CHECK_THROWS_WITH(listRgbdFolder(s.path.string()),
                      Contains("'" + s.path.string() + "': no PNG in depth/ (1) has a same-named PNG in rgb/ (1)"));
    fs::remove(s.path / "rgb/1.png");
    fs::remove(s.path / "depth/2.png");
    CHECK_THROWS_WITH(listRgbdFolder(s.path.string()),
                      Contains("no PNG in depth/ (0) has a same-named PNG in rgb/ (0)"));
}

TEST_CASE("rgbd folder: missing, unreadable, wrongly typed and mismatched images throw naming the file")
{
    RgbdDir d;
    const RgbdIntrinsics k;
    RgbdCloud out;
    const RgbdFrame ok = pair(d, colour(), depth());
    RgbdFrame f = ok;
    f.rgb_path = d.file("rgb/missing.png");
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("colour image '" + f.rgb_path + "' does not exist"));
    f = ok;
    f.depth_path = d.file("depth/missing.png");
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("depth image '" + f.depth_path + "' does not exist"));
    f = ok;
    f.rgb_path = d.text("rgb/garbage.png", "not a png");
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out),
                      Contains("colour image '" + f.rgb_path + "' cannot be read as an image"));
    f = ok;
    f.depth_path = d.image("depth/8bit.png", cv::Mat(3, 4, CV_8UC1, cv::Scalar(5)));
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("depth image '" + f.depth_path +
                                                         "' is not 16-bit single-channel (8-bit, 1 channel(s))"));
    f = ok;
    f.depth_path = d.image("depth/rgb16.png", cv::Mat(3, 4, CV_16UC3, cv::Scalar(5, 5, 5)));
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("depth image '" + f.depth_path +
                                                         "' is not 16-bit single-channel (16-bit, 3 channel(s))"));
    f = ok;
    f.rgb_path = d.image("rgb/16bit.png", cv::Mat(3, 4, CV_16UC3, cv::Scalar(5, 5, 5)));
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("colour image '" + f.rgb_path +
                                                         "' is not 8-bit grey, BGR or BGRA (16-bit, 3 channel(s))"));
    f = ok;
    f.depth_path = d.image("depth/wide.png", depth(5, 3));
    CHECK_THROWS_WITH(loadRgbdFrame(f, k, out), Contains("colour image '" + f.rgb_path + "' is 4x3 but depth image '" +
                                                         f.depth_path + "' is 5x3"));
    RgbdIntrinsics bad;
    bad.fx = 0;
    CHECK_THROWS_WITH(loadRgbdFrame(ok, bad, out),
                      Contains("fx, fy and depth_scale must be > 0") && Contains(ok.depth_path));
    bad = RgbdIntrinsics{};
    bad.depth_scale = 0;
    CHECK_THROWS_WITH(loadRgbdFrame(ok, bad, out), Contains("depth_scale must be > 0"));
    // The valid pair still loads after all that.
    loadRgbdFrame(ok, k, out);
    CHECK(out.width == 4);
}
