// ROS 2's point and image layouts on plain data (no messages, no DDS): packing smx clouds into the
// byte layout of sensor_msgs/msg/PointCloud2 and reading clouds back from a PointCloud2 or from a
// depth and colour image pair, as ROS 2 camera drivers publish them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace smx::ros2_bridge {

// What is wrong with a sample from another vendor: `kind` names the rule it breaks (the bridge
// counts refused samples by kind, metrics camera_invalid and camera_invalid_kinds), `detail` the
// values that break it. Empty kind: readable.
struct Problem
{
    std::string kind;
    std::string detail;
    bool ok() const { return kind.empty(); }
};

// Limits far above any camera, below what exhausts memory (as smx/msg/validate.h's for smx clouds).
constexpr uint64_t kMaxPoints = 1ull << 24;  // width x height of a cloud or an image
constexpr uint32_t kMaxImageSide = 1u << 15; // px
constexpr size_t kMaxFields = 64;            // PointFields of a PointCloud2

// sensor_msgs/msg/PointField datatypes.
enum class FieldType : uint8_t { Int8 = 1, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

struct Field
{
    std::string name;
    uint32_t offset = 0;
    FieldType type = FieldType::Float32;
    uint32_t count = 1;
};

// The layout smx publishes: x, y, z (FLOAT32 at 0, 4, 8), rgb (FLOAT32 at 12 whose bits are
// 0x00RRGGBB, ROS's and PCL's packed convention), and with labels a `label` (UINT32 at 16).
// point_step 16, or 20 with labels; little endian, row_step = width * point_step.
std::vector<Field> smxLayout(bool labels);
uint32_t pointStep(bool labels);

// Writes width x height points into `data` (width * height * pointStep(labels) bytes) in smxLayout.
// `rgb` and `labels` may be null (colour 0, label 0). Returns whether every point is finite (is_dense).
bool packPoints(size_t points, const float* xyz, const uint8_t* rgb, const uint32_t* labels, uint8_t* data);

// A PointCloud2 as plain data (what a reader needs of it).
struct Cloud2View
{
    uint32_t width = 0, height = 0;
    std::vector<Field> fields;
    bool bigEndian = false;
    uint32_t pointStep = 0, rowStep = 0;
    const uint8_t* data = nullptr;
    size_t size = 0;
};

// Whether unpackCloud can read `in`, by the rules of sensor_msgs/msg/PointCloud2, each a kind:
//   "is_bigendian"           big-endian data (not read)
//   "xyz fields"             no x, y or z, or one not FLOAT32/FLOAT64
//   "colour field"           rgb/rgba not FLOAT32, UINT32 or INT32
//   "field datatype"         a datatype that is not 1..8
//   "too many fields"        more than kMaxFields
//   "field past point_step"  a field (offset + size x count) ends past point_step: point_step too small
//   "fields overlap"         two fields share bytes
//   "points"                 width x height, or width or height alone, above kMaxPoints
//   "row_step"               row_step less than width x point_step
//   "data size"              data not row_step x height bytes
Problem checkCloud2(const Cloud2View& in);

// Reads x, y, z (FLOAT32 or FLOAT64) and colour (rgb or rgba, FLOAT32 or UINT32 packed as above; none:
// black) of every point into xyz (3 floats per point) and rgb (3 bytes per point), both sized by the
// caller for width x height points; the cloud keeps its width and height (organized stays organized).
// Returns "" or what is wrong with the layout (checkCloud2's detail), before anything is written.
std::string unpackCloud(const Cloud2View& in, float* xyz, uint8_t* rgb);

// Pinhole intrinsics of the depth image (CameraInfo's K: fx 0 cx / 0 fy cy / 0 0 1).
struct Intrinsics
{
    double fx = 0, fy = 0, cx = 0, cy = 0;
};

// An image as plain data (sensor_msgs/msg/Image).
struct ImageView
{
    uint32_t width = 0, height = 0, step = 0;
    std::string encoding;
    bool bigEndian = false;
    const uint8_t* data = nullptr;
    size_t size = 0;
};

// Whether `image` can be read as the depth (16UC1, mono16, 32FC1; little endian) or colour image
// (rgb8, bgr8, rgba8, bgra8, mono8), kinds: "encoding", "is_bigendian", "image size" (a side above
// kMaxImageSide), "step" (less than width x bytes per pixel), "data size" (not step x height).
Problem checkImage(const ImageView& image, bool depth);
// Intrinsics of a CameraInfo: kind "k" unless fx, fy are finite and positive and cx, cy finite.
Problem checkIntrinsics(const Intrinsics& k);
// A depth and colour image pair: each checked as above, then kind "image sizes differ", then the
// intrinsics.
Problem checkImages(const ImageView& depth, const ImageView& color, const Intrinsics& k);

// An organized cloud from a depth image (16UC1 / mono16 in millimetres times `depthScale` metres, or
// 32FC1 in metres; 0 or NaN: no depth) and a colour image of the same size (rgb8, bgr8, rgba8, bgra8
// or mono8), registered to the depth image (as realsense2_camera's aligned_depth_to_color). Returns ""
// or what is wrong (checkImages's detail).
// xyz and rgb are sized by the caller for width x height points.
std::string cloudFromImages(const ImageView& depth, const ImageView& color, const Intrinsics& k, double depthScale,
                            float* xyz, uint8_t* rgb);

} // namespace smx::ros2_bridge
