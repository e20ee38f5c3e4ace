#include <smx/perception/opencv.h>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

using namespace smx;
using Catch::Matchers::Contains;

namespace {

struct Encoding
{
    const char* name;
    int type;
};

const Encoding encodings[] = {
    {"rgb8", CV_8UC3}, {"bgr8", CV_8UC3}, {"mono8", CV_8UC1}, {"mono16", CV_16UC1}, {"32FC1", CV_32FC1}};

// A Mat of the given type with varied content (a NaN in float images).
cv::Mat makeMat(int rows, int cols, int type)
{
    cv::Mat m(rows, cols, type);
    cv::RNG rng(rows * 1000 + cols + type);
    if (type == CV_32FC1) {
        rng.fill(m, cv::RNG::UNIFORM, -100.0, 100.0);
        if (rows > 1 && cols > 1) {
            m.at<float>(1, 1) = std::numeric_limits<float>::quiet_NaN();
        }
    } else {
        rng.fill(m, cv::RNG::UNIFORM, 0, type == CV_16UC1 ? 65536 : 256);
    }
    return m;
}

// Same type, size and bytes (so NaN compares equal to the same NaN).
bool sameBytes(const cv::Mat& a, const cv::Mat& b)
{
    if (a.type() != b.type() || a.rows != b.rows || a.cols != b.cols) {
        return false;
    }
    const std::size_t rowBytes = std::size_t(a.cols) * a.elemSize();
    for (int r = 0; r < a.rows; ++r) {
        if (std::memcmp(a.ptr(r), b.ptr(r), rowBytes) != 0) {
            return false;
        }
    }
    return true;
}

}  // namespace

TEST_CASE("Image <-> Mat round trip for every encoding", "[opencv]")
{
    for (const Encoding& e : encodings) {
        CAPTURE(e.name);
        const cv::Mat mat = makeMat(7, 5, e.type);
        msg::Image img;
        img.header().frame_id("cam");
        perception::fromMat(mat, e.name, img);
        REQUIRE(img.width() == 5);
        REQUIRE(img.height() == 7);
        REQUIRE(img.encoding() == e.name);
        REQUIRE(img.step() == 5 * mat.elemSize());
        REQUIRE(img.data().size() == img.step() * 7);
        REQUIRE(img.header().frame_id() == "cam");
        REQUIRE(std::memcmp(img.data().data(), mat.data, img.data().size()) == 0);

        const cv::Mat back = perception::toMat(img);
        REQUIRE(back.type() == e.type);
        REQUIRE(sameBytes(back, mat));

        msg::Image again;
        perception::fromMat(back, e.name, again);
        REQUIRE(again.data() == img.data());
        REQUIRE(again.step() == img.step());
    }
}

TEST_CASE("A non-continuous ROI Mat converts for every encoding", "[opencv]")
{
    for (const Encoding& e : encodings) {
        CAPTURE(e.name);
        const cv::Mat big = makeMat(20, 30, e.type);
        const cv::Mat roi = big(cv::Rect(4, 3, 11, 9));
        REQUIRE_FALSE(roi.isContinuous());
        msg::Image img;
        perception::fromMat(roi, e.name, img);
        REQUIRE(img.width() == 11);
        REQUIRE(img.height() == 9);
        REQUIRE(img.step() == 11 * roi.elemSize());
        REQUIRE(img.data().size() == img.step() * 9);

        const cv::Mat back = perception::toMat(img);
        REQUIRE(back.isContinuous());
        REQUIRE(sameBytes(back, roi));
    }
}

TEST_CASE("toMat honours a padded step and copies", "[opencv]")
{
    for (const Encoding& e : encodings) {
        CAPTURE(e.name);
        const cv::Mat mat = makeMat(4, 3, e.type);
        const std::size_t rowBytes = 3 * mat.elemSize();
        const std::size_t step = rowBytes + 5;
        msg::Image img;
        img.width(3);
        img.height(4);
        img.encoding(e.name);
        img.step(std::uint32_t(step));
        img.data().assign(step * 4, 0xAB);
        for (int r = 0; r < 4; ++r) {
            std::memcpy(img.data().data() + r * step, mat.ptr(r), rowBytes);
        }
        cv::Mat back = perception::toMat(img);
        REQUIRE(sameBytes(back, mat));

        img.data().assign(img.data().size(), 0);
        REQUIRE(sameBytes(back, mat));
    }
}

TEST_CASE("Empty images convert", "[opencv]")
{
    for (const Encoding& e : encodings) {
        CAPTURE(e.name);
        msg::Image img;
        perception::fromMat(cv::Mat(0, 0, e.type), e.name, img);
        REQUIRE(img.width() == 0);
        REQUIRE(img.height() == 0);
        REQUIRE(img.data().empty());
        const cv::Mat back = perception::toMat(img);
        REQUIRE(back.empty());
        REQUIRE(back.type() == e.type);
    }
}

TEST_CASE("Bad images and Mats throw naming the encoding or field", "[opencv][errors]")
{
    msg::Image img;
    perception::fromMat(makeMat(4, 6, CV_8UC3), "rgb8", img);
    SECTION("unknown encoding in toMat")
    {
        img.encoding("yuv422");
        REQUIRE_THROWS_AS(perception::toMat(img), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toMat(img), Contains("'yuv422'"));
    }
    SECTION("data too short")
    {
        img.data().pop_back();
        REQUIRE_THROWS_AS(perception::toMat(img), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toMat(img), Contains("Image.data") && Contains("has 71 bytes")
                                                     && Contains("= 72") && Contains("rgb8"));
    }
    SECTION("data too long")
    {
        img.data().push_back(0);
        REQUIRE_THROWS_WITH(perception::toMat(img), Contains("Image.data") && Contains("has 73 bytes"));
    }
    SECTION("step shorter than a row")
    {
        img.step(17);
        img.data().resize(17 * 4);
        REQUIRE_THROWS_AS(perception::toMat(img), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toMat(img), Contains("Image.step") && Contains("is 17 bytes")
                                                     && Contains("at least 18"));
    }
    SECTION("encoding with a different pixel size")
    {
        img.encoding("32FC1");
        REQUIRE_THROWS_WITH(perception::toMat(img), Contains("Image.step") && Contains("at least 24"));
    }
    SECTION("unknown encoding in fromMat")
    {
        REQUIRE_THROWS_AS(perception::fromMat(makeMat(2, 2, CV_8UC3), "rgba8", img), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::fromMat(makeMat(2, 2, CV_8UC3), "rgba8", img), Contains("'rgba8'"));
    }
    SECTION("Mat type does not match the encoding")
    {
        const struct
        {
            int type;
            const char* encoding;
        } mismatches[] = {{CV_8UC1, "rgb8"}, {CV_8UC4, "bgr8"}, {CV_8UC3, "mono8"}, {CV_8UC1, "mono16"},
                          {CV_16UC1, "32FC1"}, {CV_64FC1, "32FC1"}, {CV_32FC1, "mono8"}};
        for (const auto& m : mismatches) {
            CAPTURE(m.encoding, m.type);
            REQUIRE_THROWS_AS(perception::fromMat(cv::Mat(2, 2, m.type), m.encoding, img), std::invalid_argument);
            REQUIRE_THROWS_WITH(perception::fromMat(cv::Mat(2, 2, m.type), m.encoding, img),
                                Contains(std::string("'") + m.encoding + "'"));
        }
    }
}
