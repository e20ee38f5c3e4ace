#include <smx/perception/pcl.h>

#include <catch2/catch.hpp>
#include <pcl/io/pcd_io.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

using namespace smx;
using Catch::Matchers::Contains;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

// Equal, with NaN equal to NaN.
bool same(float a, float b)
{
    return (std::isnan(a) && std::isnan(b)) || a == b;
}

// A w x h cloud with varied values; with invalid points, every 7th point is all NaN and every 11th has only z NaN.
template <typename Msg>
Msg makeCloud(std::uint32_t w, std::uint32_t h, bool withInvalid)
{
    Msg m;
    m.header().frame_id("camera");
    m.header().stamp_ns(1'700'000'000'123'456'000);
    m.width(w);
    m.height(h);
    const std::size_t n = std::size_t(w) * h;
    m.xyz().resize(3 * n);
    m.rgb().resize(3 * n);
    for (std::size_t i = 0; i < n; ++i) {
        m.xyz()[3 * i] = 0.01f * float(i) - 1.5f;
        m.xyz()[3 * i + 1] = -0.02f * float(i) + 0.25f;
        m.xyz()[3 * i + 2] = 0.5f + 0.001f * float(i);
        if (withInvalid && i % 7 == 3) {
            m.xyz()[3 * i] = m.xyz()[3 * i + 1] = m.xyz()[3 * i + 2] = kNan;
        } else if (withInvalid && i % 11 == 5) {
            m.xyz()[3 * i + 2] = kNan;
        }
        m.rgb()[3 * i] = std::uint8_t(i * 3);
        m.rgb()[3 * i + 1] = std::uint8_t(255 - i);
        m.rgb()[3 * i + 2] = std::uint8_t(i * 7 + 1);
    }
    if constexpr (std::is_same_v<Msg, msg::LabeledPointCloud>) {
        m.labels().resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            m.labels()[i] = std::uint32_t(i % 5 == 0 ? 0 : i * 1000 + 1);
        }
    }
    return m;
}

// Field-by-field equality of two messages (xyz with NaN == NaN).
template <typename Msg>
void requireEqual(const Msg& a, const Msg& b)
{
    REQUIRE(a.width() == b.width());
    REQUIRE(a.height() == b.height());
    REQUIRE(a.header().frame_id() == b.header().frame_id());
    REQUIRE(a.header().stamp_ns() == b.header().stamp_ns());
    REQUIRE(a.xyz().size() == b.xyz().size());
    for (std::size_t i = 0; i < a.xyz().size(); ++i) {
        if (!same(a.xyz()[i], b.xyz()[i])) {
            FAIL("xyz[" << i << "]: " << a.xyz()[i] << " != " << b.xyz()[i]);
        }
    }
    REQUIRE(a.rgb() == b.rgb());
    if constexpr (std::is_same_v<Msg, msg::LabeledPointCloud>) {
        REQUIRE(a.labels() == b.labels());
    }
}

// The PCL cloud holds exactly the message's points; returns the number of finite points.
template <typename Msg, typename Point>
std::size_t requireMatches(const Msg& m, const pcl::PointCloud<Point>& c)
{
    REQUIRE(c.width == m.width());
    REQUIRE(c.height == m.height());
    REQUIRE(c.size() == std::size_t(m.width()) * m.height());
    REQUIRE(c.isOrganized() == (m.height() > 1));
    std::size_t finite = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
        const Point& p = c[i];
        if (!same(p.x, m.xyz()[3 * i]) || !same(p.y, m.xyz()[3 * i + 1]) || !same(p.z, m.xyz()[3 * i + 2])) {
            FAIL("point " << i << " xyz differs");
        }
        if (p.r != m.rgb()[3 * i] || p.g != m.rgb()[3 * i + 1] || p.b != m.rgb()[3 * i + 2] || p.a != 255) {
            FAIL("point " << i << " rgba differs");
        }
        if constexpr (std::is_same_v<Point, pcl::PointXYZRGBL>) {
            REQUIRE(p.label == m.labels()[i]);
        }
        finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    }
    REQUIRE(c.is_dense == (finite == c.size()));
    return finite;
}

}  // namespace

TEST_CASE("PointCloud round trip through PCL keeps every field", "[pcl]")
{
    struct Case
    {
        std::uint32_t w, h;
        bool invalid;
    };
    const Case cases[] = {{8, 6, true}, {8, 6, false}, {50, 1, true}, {50, 1, false}, {1, 1, false}, {0, 0, false}};
    for (const Case& c : cases) {
        CAPTURE(c.w, c.h, c.invalid);
        const auto in = makeCloud<msg::PointCloud>(c.w, c.h, c.invalid);
        pcl::PointCloud<pcl::PointXYZRGBA> cloud;
        perception::toPcl(in, cloud);
        const std::size_t finite = requireMatches(in, cloud);
        REQUIRE(cloud.is_dense == !c.invalid);
        REQUIRE((finite < cloud.size()) == c.invalid);
        REQUIRE(cloud.header.frame_id == "camera");
        REQUIRE(cloud.header.stamp == 1'700'000'000'123'456u);

        msg::PointCloud out;
        perception::fromPcl(cloud, out);
        requireEqual(in, out);
    }
}

TEST_CASE("NaN points stay NaN in both directions", "[pcl]")
{
    pcl::PointCloud<pcl::PointXYZRGBA> cloud(2, 2);
    cloud[0].x = cloud[0].y = cloud[0].z = kNan;
    cloud[1].x = 1.0f;
    cloud[1].y = 2.0f;
    cloud[1].z = 3.0f;
    cloud[2].z = kNan;
    cloud[3].x = std::numeric_limits<float>::infinity();
    msg::PointCloud m;
    perception::fromPcl(cloud, m);
    REQUIRE(std::isnan(m.xyz()[0]));
    REQUIRE(std::isnan(m.xyz()[1]));
    REQUIRE(std::isnan(m.xyz()[2]));
    REQUIRE(m.xyz()[3] == 1.0f);
    REQUIRE(m.xyz()[5] == 3.0f);
    REQUIRE(std::isnan(m.xyz()[8]));
    REQUIRE(std::isinf(m.xyz()[9]));

    pcl::PointCloud<pcl::PointXYZRGBA> back;
    perception::toPcl(m, back);
    REQUIRE_FALSE(back.is_dense);
    REQUIRE(std::isnan(back[0].x));
    REQUIRE(std::isnan(back[2].z));
    REQUIRE(std::isinf(back[3].x));
    REQUIRE(back[1].z == 3.0f);
}

TEST_CASE("toPcl reuses a larger output cloud and resets its fields", "[pcl]")
{
    pcl::PointCloud<pcl::PointXYZRGBA> cloud(20, 20);
    cloud.is_dense = false;
    const auto in = makeCloud<msg::PointCloud>(5, 1, false);
    perception::toPcl(in, cloud);
    requireMatches(in, cloud);
    REQUIRE(cloud.is_dense);
    REQUIRE_FALSE(cloud.isOrganized());
}

TEST_CASE("LabeledPointCloud round trip through PointXYZRGBL keeps every field", "[pcl]")
{
    for (std::uint32_t h : {1u, 4u, 0u}) {
        const std::uint32_t w = h == 0 ? 0 : 9;
        CAPTURE(w, h);
        const auto in = makeCloud<msg::LabeledPointCloud>(w, h, true);
        pcl::PointCloud<pcl::PointXYZRGBL> cloud;
        perception::toPcl(in, cloud);
        requireMatches(in, cloud);

        msg::LabeledPointCloud out;
        perception::fromPcl(cloud, out);
        requireEqual(in, out);
    }
}

TEST_CASE("PointXYZRGBL round trip through LabeledPointCloud keeps every field", "[pcl]")
{
    pcl::PointCloud<pcl::PointXYZRGBL> cloud(3, 2);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        cloud[i].x = float(i);
        cloud[i].y = i == 4 ? kNan : -float(i);
        cloud[i].z = 2.0f;
        cloud[i].r = std::uint8_t(10 * i);
        cloud[i].g = std::uint8_t(20 * i);
        cloud[i].b = std::uint8_t(30 * i);
        cloud[i].a = 255;
        cloud[i].label = std::uint32_t(100 + i);
    }
    cloud.is_dense = false;
    msg::LabeledPointCloud m;
    perception::fromPcl(cloud, m);
    requireMatches(m, cloud);

    pcl::PointCloud<pcl::PointXYZRGBL> back;
    perception::toPcl(m, back);
    REQUIRE(back.width == 3);
    REQUIRE(back.height == 2);
    REQUIRE_FALSE(back.is_dense);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        REQUIRE(same(back[i].x, cloud[i].x));
        REQUIRE(same(back[i].y, cloud[i].y));
        REQUIRE(same(back[i].z, cloud[i].z));
        REQUIRE(back[i].rgba == cloud[i].rgba);
        REQUIRE(back[i].label == cloud[i].label);
    }
}

TEST_CASE("Labels from a separate vector, and dropped on the way back", "[pcl]")
{
    const auto plain = makeCloud<msg::PointCloud>(4, 3, true);
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    perception::toPcl(plain, cloud);
    std::vector<std::uint32_t> labels(cloud.size());
    for (std::size_t i = 0; i < labels.size(); ++i) {
        labels[i] = std::uint32_t(i * 3);
    }

    msg::LabeledPointCloud labeled;
    perception::fromPcl(cloud, labels, labeled);
    REQUIRE(labeled.width() == 4);
    REQUIRE(labeled.height() == 3);
    REQUIRE(labeled.labels() == labels);
    REQUIRE(labeled.rgb() == plain.rgb());
    REQUIRE(labeled.header().frame_id() == "camera");

    pcl::PointCloud<pcl::PointXYZRGBA> back;
    perception::toPcl(labeled, back);
    requireMatches(plain, back);
}

TEST_CASE("Malformed PointCloud messages throw naming the field and sizes", "[pcl][errors]")
{
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    auto m = makeCloud<msg::PointCloud>(3, 2, false);
    SECTION("xyz too short")
    {
        m.xyz().pop_back();
        REQUIRE_THROWS_AS(perception::toPcl(m, cloud), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toPcl(m, cloud), Contains("PointCloud.xyz") && Contains("has 17 elements")
                                                          && Contains("expected 18"));
    }
    SECTION("xyz too long")
    {
        m.xyz().push_back(1.0f);
        REQUIRE_THROWS_WITH(perception::toPcl(m, cloud), Contains("PointCloud.xyz") && Contains("has 19 elements")
                                                          && Contains("expected 18"));
    }
    SECTION("rgb wrong")
    {
        m.rgb().resize(6);
        REQUIRE_THROWS_AS(perception::toPcl(m, cloud), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toPcl(m, cloud), Contains("PointCloud.rgb") && Contains("has 6 elements")
                                                          && Contains("expected 18"));
    }
    SECTION("width and height disagree with the data")
    {
        m.height(3);
        REQUIRE_THROWS_WITH(perception::toPcl(m, cloud), Contains("PointCloud.xyz") && Contains("expected 27"));
    }
    SECTION("empty data for a non-empty size")
    {
        m.xyz().clear();
        m.rgb().clear();
        REQUIRE_THROWS_WITH(perception::toPcl(m, cloud), Contains("PointCloud.xyz") && Contains("has 0 elements"));
    }
}

TEST_CASE("Malformed LabeledPointCloud messages throw naming the field and sizes", "[pcl][errors]")
{
    pcl::PointCloud<pcl::PointXYZRGBL> labeledCloud;
    pcl::PointCloud<pcl::PointXYZRGBA> colourCloud;
    auto m = makeCloud<msg::LabeledPointCloud>(2, 2, false);
    // Both conversions refuse m, naming the field; the labeled one also its size and the expected size.
    const auto checkRefused = [&](const std::string& field, size_t has, size_t expected) {
        const std::string name = "LabeledPointCloud." + field;
        REQUIRE_THROWS_AS(perception::toPcl(m, labeledCloud), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::toPcl(m, labeledCloud),
                            Contains(name) && Contains("has " + std::to_string(has) + " elements") &&
                                Contains("expected " + std::to_string(expected)));
        REQUIRE_THROWS_WITH(perception::toPcl(m, colourCloud), Contains(name));
    };
    SECTION("xyz wrong")
    {
        m.xyz().resize(3);
        checkRefused("xyz", 3, 12);
    }
    SECTION("rgb wrong")
    {
        m.rgb().resize(13);
        checkRefused("rgb", 13, 12);
    }
    SECTION("labels wrong")
    {
        m.labels().resize(3);
        checkRefused("labels", 3, 4);
    }
}

TEST_CASE("Malformed PCL inputs throw", "[pcl][errors]")
{
    pcl::PointCloud<pcl::PointXYZRGBA> cloud(4, 2);
    SECTION("labels vector of the wrong size")
    {
        msg::LabeledPointCloud m;
        const std::vector<std::uint32_t> labels(7, 1);
        REQUIRE_THROWS_AS(perception::fromPcl(cloud, labels, m), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::fromPcl(cloud, labels, m), Contains("labels") && Contains("has 7 elements")
                                                                     && Contains("= 8"));
    }
    SECTION("points disagree with width x height")
    {
        cloud.points.pop_back();
        msg::PointCloud m;
        REQUIRE_THROWS_AS(perception::fromPcl(cloud, m), std::invalid_argument);
        REQUIRE_THROWS_WITH(perception::fromPcl(cloud, m), Contains("7 points") && Contains("4x2 = 8"));
    }
}

TEST_CASE("A recorded Kinect PCD converts round trip", "[pcl][data]")
{
    const std::filesystem::path file = std::filesystem::path(SMX_DATA_DIR) / "pcl/milk_cartoon_all_small_clorox.pcd";
    if (!std::filesystem::exists(file)) {
        FAIL("missing test data: " << file.string() << " not found (data/pcl/ of the repository)");
    }
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    REQUIRE(pcl::io::loadPCDFile(file.string(), cloud) == 0);
    REQUIRE(cloud.width == 640);
    REQUIRE(cloud.height == 480);

    msg::PointCloud m;
    perception::fromPcl(cloud, m);
    REQUIRE(m.width() == 640);
    REQUIRE(m.height() == 480);

    pcl::PointCloud<pcl::PointXYZRGBA> back;
    perception::toPcl(m, back);
    REQUIRE(requireMatches(m, back) == 241407);
    REQUIRE_FALSE(back.is_dense);
    for (std::size_t i = 0; i < cloud.size(); ++i) {
        if (!same(back[i].x, cloud[i].x) || !same(back[i].y, cloud[i].y) || !same(back[i].z, cloud[i].z)
            || back[i].r != cloud[i].r || back[i].g != cloud[i].g || back[i].b != cloud[i].b) {
            FAIL("point " << i << " differs after the round trip");
        }
    }
}

TEST_CASE("VGA conversion time", "[.][bench]")
{
    const auto m = makeCloud<msg::PointCloud>(640, 480, true);
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    msg::PointCloud back;
    perception::toPcl(m, cloud);
    perception::fromPcl(cloud, back);
    const int runs = 200;
    using Clock = std::chrono::steady_clock;
    auto t0 = Clock::now();
    for (int i = 0; i < runs; ++i) {
        perception::toPcl(m, cloud);
    }
    auto t1 = Clock::now();
    for (int i = 0; i < runs; ++i) {
        perception::fromPcl(cloud, back);
    }
    auto t2 = Clock::now();
    auto t3 = Clock::now();
    for (int i = 0; i < runs; ++i) {
        pcl::PointCloud<pcl::PointXYZRGBA> c;
        perception::toPcl(m, c);
    }
    auto t4 = Clock::now();
    const auto us = [&](Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count() / runs; };
    WARN("VGA toPcl (reused cloud): " << us(t1 - t0) << " us; toPcl (new cloud): " << us(t4 - t3)
                                      << " us; fromPcl (reused msg): " << us(t2 - t1) << " us");
    requireEqual(m, back);
}
