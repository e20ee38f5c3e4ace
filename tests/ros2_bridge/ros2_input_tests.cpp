// The Ros2Bridge's camera input on ROS 2 messages (components/ros2_bridge/component/ros2_input.h):
// every malformed PointCloud2, Image and CameraInfo is refused with the kind of the rule it breaks
// and what is wrong, before anything is allocated for it; refusals are counted by kind.
#include "ros2_input.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <limits>

using namespace smx::ros2_bridge;

namespace {

// A w x h PointCloud2 in smx's layout (x y z rgb, FLOAT32, point_step 16), point i at (i, 2i, 3i).
ros_sensor::PointCloud2_ cloud2(uint32_t w, uint32_t h)
{
    ros_sensor::PointCloud2_ m;
    m.width(w);
    m.height(h);
    for (const Field& f : smxLayout(false)) {
        ros_sensor::PointField_ pf;
        pf.name(f.name);
        pf.offset(f.offset);
        pf.datatype(uint8_t(f.type));
        pf.count(1);
        m.fields().push_back(pf);
    }
    m.point_step(16);
    m.row_step(16 * w);
    m.data().resize(size_t{16} * w * h);
    for (size_t i = 0; i < size_t{w} * h; ++i) {
        const float p[3] = {float(i), float(2 * i), float(3 * i)};
        std::memcpy(m.data().data() + 16 * i, p, 12);
    }
    return m;
}

// Refused with `kind`, xyz and rgb untouched.
void requireRefused(const ros_sensor::PointCloud2_& m, const std::string& kind, const std::string& detail)
{
    std::vector<float> xyz{42.0f};
    std::vector<uint8_t> rgb{7};
    const Problem p = readCloud2(m, xyz, rgb);
    INFO(p.kind << ": " << p.detail);
    CHECK(p.kind == kind);
    CHECK(p.detail.find(detail) != std::string::npos);
    CHECK(xyz == std::vector<float>{42.0f});
    CHECK(rgb == std::vector<uint8_t>{7});
}

ros_sensor::Image_ image(uint32_t w, uint32_t h, const std::string& encoding, uint32_t bytesPerPixel)
{
    ros_sensor::Image_ m;
    m.width(w);
    m.height(h);
    m.encoding(encoding);
    m.step(w * bytesPerPixel);
    m.data().resize(size_t{w} * h * bytesPerPixel, 1);
    return m;
}

} // namespace

TEST_CASE("a well-formed ROS 2 PointCloud2 is read into the camera cloud")
{
    const auto m = cloud2(3, 2);
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
    REQUIRE(readCloud2(m, xyz, rgb).ok());
    REQUIRE(xyz.size() == 18);
    CHECK(xyz[3 * 5 + 2] == 15.0f);
    CHECK(rgb.size() == 18);
}

TEST_CASE("a PointCloud2 whose point_step is smaller than its fields is refused as field past point_step")
{
    auto m = cloud2(4, 1);
    m.point_step(12); // rgb at 12 ends at 16
    requireRefused(m, "field past point_step", "'rgb' at offset 12 ends past point_step 12");
    auto counted = cloud2(4, 1);
    counted.fields()[0].count(5); // x as 5 floats: 20 bytes from 0
    requireRefused(counted, "field past point_step", "'x' at offset 0 (5 x 4 bytes) ends past point_step 16");
    auto wide = cloud2(4, 1);
    wide.fields()[3].offset(std::numeric_limits<uint32_t>::max()); // no wrap-around past 2^32
    requireRefused(wide, "field past point_step", "ends past point_step 16");
}

TEST_CASE("a PointCloud2 whose data is not row_step x height bytes is refused as data size")
{
    auto shortData = cloud2(4, 2);
    shortData.data().resize(shortData.data().size() - 1);
    requireRefused(shortData, "data size", "data holds 127 bytes, expected row_step 64 x height 2 = 128");
    auto longData = cloud2(4, 2);
    longData.data().resize(longData.data().size() + 16);
    requireRefused(longData, "data size", "data holds 144 bytes");
    auto claims = cloud2(4, 2);
    claims.height(1u << 20); // far more rows than the data holds: refused before any allocation
    claims.width(16);
    claims.row_step(256);
    requireRefused(claims, "data size", "expected row_step 256 x height 1048576");
}

TEST_CASE("a PointCloud2 whose fields overlap is refused as fields overlap")
{
    auto m = cloud2(2, 1);
    m.fields()[3].offset(8); // rgb over z
    requireRefused(m, "fields overlap", "'z' (bytes 8..11) and 'rgb' (bytes 8..11) overlap");
    auto twice = cloud2(2, 1);
    twice.fields().push_back(twice.fields()[1]);
    requireRefused(twice, "fields overlap", "'y'");
}

TEST_CASE("a PointCloud2 with a bad datatype, too few fields, a short row_step or too many points is refused")
{
    auto type = cloud2(2, 1);
    type.fields()[3].datatype(9);
    requireRefused(type, "field datatype", "'rgb' is of datatype 9");
    auto noZ = cloud2(2, 1);
    noZ.fields().erase(noZ.fields().begin() + 2);
    requireRefused(noZ, "xyz fields", "no field 'z'");
    auto row = cloud2(2, 1);
    row.row_step(16);
    requireRefused(row, "row_step", "row_step 16 is less than width 2 x point_step 16");
    auto many = cloud2(1, 1);
    many.width(1u << 13);
    many.height(1u << 12);
    requireRefused(many, "points", "width 8192 x height 4096 points");
    auto rows = cloud2(0, 1); // no points, 2^31 empty rows (found by fuzz_ros2_bridge: a long loop)
    rows.height(1u << 31);
    rows.row_step(0);
    requireRefused(rows, "points", "width 0 x height 2147483648 points");
    auto fields = cloud2(1, 1);
    for (int i = 0; i < 70; ++i)
        fields.fields().push_back(fields.fields()[0]);
    requireRefused(fields, "too many fields", "at most 64");
    auto big = cloud2(1, 1);
    big.is_bigendian(true);
    requireRefused(big, "is_bigendian", "big-endian");
}

TEST_CASE("ROS 2 images and CameraInfo that cannot be read are refused with their kind")
{
    const auto depth = image(4, 3, "16UC1", 2);
    const auto colour = image(4, 3, "bgr8", 3);
    const Intrinsics k{500, 500, 2, 1.5};
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
    REQUIRE(readImages(depth, colour, k, 0.001, xyz, rgb).ok());
    CHECK(xyz.size() == 36);

    auto kindOf = [&](const ros_sensor::Image_& d, const ros_sensor::Image_& c, const Intrinsics& i) {
        std::vector<float> x{1.0f};
        std::vector<uint8_t> r;
        const Problem p = readImages(d, c, i, 0.001, x, r);
        CHECK(x.size() == 1); // nothing resized
        return p.kind;
    };
    auto shortDepth = depth;
    shortDepth.data().pop_back();
    CHECK(kindOf(shortDepth, colour, k) == "data size");
    CHECK(checkImage(viewOf(shortDepth), true).detail == "depth image: step 8 x height 3 = 24 bytes, data holds 23");
    auto step = colour;
    step.step(11);
    CHECK(kindOf(depth, step, k) == "step");
    CHECK(checkImage(viewOf(step), false).detail == "colour image: step 11 is less than width 4 x 3 bytes (bgr8)");
    auto yuv = colour;
    yuv.encoding("yuv422");
    CHECK(kindOf(depth, yuv, k) == "encoding");
    CHECK(kindOf(depth, image(4, 2, "bgr8", 3), k) == "image sizes differ");
    auto huge = image(1, 1, "mono8", 1);
    huge.width(1u << 16);
    huge.step(1u << 16);
    CHECK(checkImage(viewOf(huge), false).kind == "image size");
    auto bigEndian = depth;
    bigEndian.is_bigendian(1);
    CHECK(checkImage(viewOf(bigEndian), true).kind == "is_bigendian");

    ros_sensor::CameraInfo_ info;
    CHECK(checkIntrinsics(intrinsicsOf(info)).kind == "k"); // all zero
    info.k({500, 0, 320, 0, 500, 240, 0, 0, 1});
    CHECK(checkIntrinsics(intrinsicsOf(info)).ok());
    info.k()[2] = std::numeric_limits<double>::quiet_NaN();
    CHECK(checkIntrinsics(intrinsicsOf(info)).kind == "k");
    CHECK(kindOf(depth, colour, Intrinsics{-1, 500, 2, 1}) == "k");
}

TEST_CASE("refused samples are counted by kind, the first of each kind to be logged")
{
    Refusals r;
    CHECK(r.count("data size"));
    CHECK_FALSE(r.count("data size"));
    CHECK(r.count("fields overlap"));
    CHECK(r.total() == 3);
    CHECK(r.kinds() == "data size: 2, fields overlap: 1");
}
