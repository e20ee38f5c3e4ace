#include <smx/ros2_bridge/point_cloud2.h>
#include <smx/ros2_bridge/ros_names.h>

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

using namespace smx::ros2_bridge;

namespace {

const float kNan = std::numeric_limits<float>::quiet_NaN();

Cloud2View viewOf(const std::vector<uint8_t>& data, uint32_t w, uint32_t h, bool labels)
{
    Cloud2View v;
    v.width = w;
    v.height = h;
    v.fields = smxLayout(labels);
    v.pointStep = pointStep(labels);
    v.rowStep = w * v.pointStep;
    v.data = data.data();
    v.size = data.size();
    return v;
}

template <class T>
void put(std::vector<uint8_t>& d, size_t at, T value)
{
    std::memcpy(d.data() + at, &value, sizeof(T));
}

}  // namespace

TEST_CASE("smx's PointCloud2 layout is x y z rgb (FLOAT32) and a UINT32 label, ROS's packed rgb")
{
    const auto f = smxLayout(true);
    REQUIRE(f.size() == 5);
    CHECK(f[0].name == "x");
    CHECK(f[2].offset == 8);
    CHECK(f[3].name == "rgb");
    CHECK(f[3].offset == 12);
    CHECK(f[3].type == FieldType::Float32);
    CHECK(f[4].name == "label");
    CHECK(f[4].type == FieldType::UInt32);
    CHECK(pointStep(true) == 20);
    CHECK(pointStep(false) == 16);
    CHECK(smxLayout(false).size() == 4);

    const float xyz[3] = {0.5f, -1.25f, 2.0f};
    const uint8_t rgb[3] = {0x12, 0x34, 0x56};
    const uint32_t label = 7;
    std::vector<uint8_t> data(20);
    CHECK(packPoints(1, xyz, rgb, &label, data.data()));
    uint32_t packed = 0;
    std::memcpy(&packed, data.data() + 12, 4);
    CHECK(packed == 0x00123456u);  // 0x00RRGGBB in a little-endian word: bytes B G R 0
    CHECK(data[12] == 0x56);
    CHECK(data[14] == 0x12);
    uint32_t l = 0;
    std::memcpy(&l, data.data() + 16, 4);
    CHECK(l == 7);
}

TEST_CASE("an organized cloud with invalid pixels goes to PointCloud2 and back unchanged, is_dense false")
{
    const uint32_t w = 4, h = 3;
    std::vector<float> xyz(3 * w * h);
    std::vector<uint8_t> rgb(3 * w * h);
    std::vector<uint32_t> labels(w * h);
    for (size_t i = 0; i < w * h; ++i) {
        for (int k = 0; k < 3; ++k) xyz[3 * i + k] = 0.1f * float(i) + float(k);
        for (int k = 0; k < 3; ++k) rgb[3 * i + k] = uint8_t(i * 10 + k);
        labels[i] = uint32_t(i % 3);
    }
    xyz[3 * 5] = xyz[3 * 5 + 1] = xyz[3 * 5 + 2] = kNan;
    std::vector<uint8_t> data(w * h * pointStep(true));
    CHECK_FALSE(packPoints(w * h, xyz.data(), rgb.data(), labels.data(), data.data()));

    std::vector<float> xyz2(3 * w * h);
    std::vector<uint8_t> rgb2(3 * w * h);
    REQUIRE(unpackCloud(viewOf(data, w, h, true), xyz2.data(), rgb2.data()).empty());
    for (size_t i = 0; i < 3 * w * h; ++i) {
        if (std::isnan(xyz[i])) CHECK(std::isnan(xyz2[i]));
        else CHECK(xyz2[i] == xyz[i]);
    }
    CHECK(rgb2 == rgb);

    std::vector<uint8_t> dense(w * h * pointStep(false));
    xyz[3 * 5] = xyz[3 * 5 + 1] = xyz[3 * 5 + 2] = 1.0f;
    CHECK(packPoints(w * h, xyz.data(), rgb.data(), nullptr, dense.data()));
}

TEST_CASE("a camera driver's layout: padding, rgba as UINT32, FLOAT64 coordinates, row padding")
{
    // x y z FLOAT64 at 0, 8, 16, rgba UINT32 at 28, point_step 32, row_step with 8 bytes of padding.
    const uint32_t w = 2, h = 2, step = 32, row = w * step + 8;
    std::vector<uint8_t> data(row * h, 0xee);
    for (uint32_t r = 0; r < h; ++r)
        for (uint32_t c = 0; c < w; ++c) {
            const size_t at = r * row + c * step;
            put<double>(data, at, 1.0 + c);
            put<double>(data, at + 8, 2.0 + r);
            put<double>(data, at + 16, 3.5);
            put<uint32_t>(data, at + 28, 0xff0a0b0cu);  // a r g b
        }
    Cloud2View v;
    v.width = w;
    v.height = h;
    v.fields = {{"x", 0, FieldType::Float64, 1}, {"y", 8, FieldType::Float64, 1}, {"z", 16, FieldType::Float64, 1},
                {"rgba", 28, FieldType::UInt32, 1}};
    v.pointStep = step;
    v.rowStep = row;
    v.data = data.data();
    v.size = data.size();
    std::vector<float> xyz(3 * w * h);
    std::vector<uint8_t> rgb(3 * w * h);
    REQUIRE(unpackCloud(v, xyz.data(), rgb.data()).empty());
    CHECK(xyz[0] == 1.0f);
    CHECK(xyz[3] == 2.0f);       // second column
    CHECK(xyz[3 * 2 + 1] == 3.0f); // second row
    CHECK(xyz[3 * 3 + 2] == 3.5f);
    CHECK(rgb[0] == 0x0a);
    CHECK(rgb[1] == 0x0b);
    CHECK(rgb[2] == 0x0c);
}

TEST_CASE("a PointCloud2 that cannot be read says what is wrong, and writes nothing")
{
    const uint32_t w = 2, h = 1;
    std::vector<uint8_t> data(w * pointStep(false));
    std::vector<float> xyz(6, 42.0f);
    std::vector<uint8_t> rgb(6);
    Cloud2View v = viewOf(data, w, h, false);

    SECTION("no z")
    {
        v.fields.erase(v.fields.begin() + 2);
        CHECK(unpackCloud(v, xyz.data(), rgb.data()) == "fields: no field 'z'");
    }
    SECTION("big endian")
    {
        v.bigEndian = true;
        CHECK(unpackCloud(v, xyz.data(), rgb.data()).find("big-endian") != std::string::npos);
    }
    SECTION("x as UINT8")
    {
        v.fields[0].type = FieldType::UInt8;
        CHECK(unpackCloud(v, xyz.data(), rgb.data()).find("'x' is of datatype 2") != std::string::npos);
    }
    SECTION("a field past point_step")
    {
        v.fields[3].offset = 14;
        CHECK(unpackCloud(v, xyz.data(), rgb.data()) == "fields: 'rgb' at offset 14 ends past point_step 16");
    }
    SECTION("data too short")
    {
        v.size = data.size() - 1;
        CHECK(unpackCloud(v, xyz.data(), rgb.data()) == "data holds 31 bytes, expected row_step 32 x height 1 = 32");
    }
    SECTION("row_step too small")
    {
        v.rowStep = 16;
        CHECK(unpackCloud(v, xyz.data(), rgb.data()).find("row_step 16 is less than") == 0);
    }
    CHECK(xyz[0] == 42.0f);
}

TEST_CASE("depth and colour images make an organized cloud by the pinhole model")
{
    const uint32_t w = 3, h = 2;
    std::vector<uint8_t> depth(w * h * 2), colour(w * h * 3);
    const uint16_t mm[6] = {1000, 0, 2000, 1500, 1500, 1500};
    std::memcpy(depth.data(), mm, sizeof mm);
    for (size_t i = 0; i < w * h; ++i) colour[3 * i] = uint8_t(i), colour[3 * i + 1] = 100, colour[3 * i + 2] = 200;
    const ImageView d{w, h, w * 2, "16UC1", false, depth.data(), depth.size()};
    const ImageView bgr{w, h, w * 3, "bgr8", false, colour.data(), colour.size()};
    const Intrinsics k{500, 400, 1, 0.5};
    std::vector<float> xyz(3 * w * h);
    std::vector<uint8_t> rgb(3 * w * h);
    REQUIRE(cloudFromImages(d, bgr, k, 0.001, xyz.data(), rgb.data()).empty());
    // Pixel (u 2, v 0) at 2 m: X = (2 - 1) * 2 / 500, Y = (0 - 0.5) * 2 / 400.
    CHECK(xyz[3 * 2] == Approx(0.004));
    CHECK(xyz[3 * 2 + 1] == Approx(-0.0025));
    CHECK(xyz[3 * 2 + 2] == Approx(2.0));
    CHECK(std::isnan(xyz[3 * 1 + 2]));  // depth 0: no point
    CHECK(rgb[0] == 200);                // bgr8: red is the third byte
    CHECK(rgb[2] == 0);
    CHECK(rgb[3 * 4 + 2] == 4);

    std::vector<uint8_t> metres(w * h * 4);
    const float m[6] = {1.0f, kNan, 2.0f, 1.5f, 0.0f, 1.5f};
    std::memcpy(metres.data(), m, sizeof m);
    const ImageView f{w, h, w * 4, "32FC1", false, metres.data(), metres.size()};
    REQUIRE(cloudFromImages(f, bgr, k, 0.001, xyz.data(), rgb.data()).empty());
    CHECK(xyz[2] == 1.0f);
    CHECK(std::isnan(xyz[3 * 1 + 2]));
    CHECK(std::isnan(xyz[3 * 4 + 2]));

    const ImageView small{w, 1, w * 3, "bgr8", false, colour.data(), colour.size()};
    CHECK(cloudFromImages(d, small, k, 0.001, xyz.data(), rgb.data()).find("differ in size") != std::string::npos);
    const ImageView yuv{w, h, w * 2, "yuv422", false, colour.data(), colour.size()};
    CHECK(cloudFromImages(d, yuv, k, 0.001, xyz.data(), rgb.data()).find("colour encoding 'yuv422'") == 0);
    const ImageView shortDepth{w, h, w * 2, "16UC1", false, depth.data(), depth.size() - 2};
    CHECK(cloudFromImages(shortDepth, bgr, k, 0.001, xyz.data(), rgb.data()).find("depth image: step") == 0);
    CHECK(cloudFromImages(d, bgr, Intrinsics{}, 0.001, xyz.data(), rgb.data()).find("positive focal") != std::string::npos);
}

TEST_CASE("ROS 2 topic names map to rt/ DDS topics, bad names are refused with the reason")
{
    CHECK(ddsTopic("/camera/points") == "rt/camera/points");
    CHECK(ddsTopic("/a_1/b") == "rt/a_1/b");
    CHECK_THROWS_WITH(ddsTopic("camera/points"), Catch::Contains("must start with '/'"));
    CHECK_THROWS_WITH(ddsTopic("/camera/"), Catch::Contains("must not end with '/'"));
    CHECK_THROWS_WITH(ddsTopic("/camera//points"), Catch::Contains("empty token"));
    CHECK_THROWS_WITH(ddsTopic("/camera/3d"), Catch::Contains("starts with a digit"));
    CHECK_THROWS_WITH(ddsTopic("/camera-points"), Catch::Contains("character '-'"));
}

TEST_CASE("stamps: ns since the epoch to builtin_interfaces/Time and back")
{
    const RosTime t = toRosTime(1766530800123456789LL);
    CHECK(t.sec == 1766530800);
    CHECK(t.nanosec == 123456789u);
    CHECK(fromRosTime(t) == 1766530800123456789LL);
    const RosTime before = toRosTime(-1);
    CHECK(before.sec == -1);
    CHECK(before.nanosec == 999999999u);
    CHECK(fromRosTime(before) == -1);
}
