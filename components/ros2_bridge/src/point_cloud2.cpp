#include <smx/ros2_bridge/point_cloud2.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace smx::ros2_bridge {
namespace {

size_t sizeOf(FieldType t)
{
    switch (t) {
    case FieldType::Int8:
    case FieldType::UInt8: return 1;
    case FieldType::Int16:
    case FieldType::UInt16: return 2;
    case FieldType::Int32:
    case FieldType::UInt32:
    case FieldType::Float32: return 4;
    case FieldType::Float64: return 8;
    }
    return 0;
}

const Field* find(const std::vector<Field>& fields, const char* name)
{
    for (const Field& f : fields)
        if (f.name == name) return &f;
    return nullptr;
}

float readCoordinate(const uint8_t* p, FieldType t)
{
    if (t == FieldType::Float32) {
        float f;
        std::memcpy(&f, p, 4);
        return f;
    }
    double d;
    std::memcpy(&d, p, 8);
    return float(d);
}

}  // namespace

std::vector<Field> smxLayout(bool labels)
{
    std::vector<Field> f = {{"x", 0, FieldType::Float32, 1},
                            {"y", 4, FieldType::Float32, 1},
                            {"z", 8, FieldType::Float32, 1},
                            {"rgb", 12, FieldType::Float32, 1}};
    if (labels) f.push_back({"label", 16, FieldType::UInt32, 1});
    return f;
}

uint32_t pointStep(bool labels) { return labels ? 20 : 16; }

bool packPoints(size_t points, const float* xyz, const uint8_t* rgb, const uint32_t* labels, uint8_t* data)
{
    const size_t step = pointStep(labels != nullptr);
    bool dense = true;
    for (size_t i = 0; i < points; ++i) {
        uint8_t* p = data + i * step;
        std::memcpy(p, xyz + 3 * i, 12);
        dense = dense && std::isfinite(xyz[3 * i]) && std::isfinite(xyz[3 * i + 1]) && std::isfinite(xyz[3 * i + 2]);
        const uint32_t packed =
            rgb ? (uint32_t(rgb[3 * i]) << 16) | (uint32_t(rgb[3 * i + 1]) << 8) | uint32_t(rgb[3 * i + 2]) : 0;
        std::memcpy(p + 12, &packed, 4);
        if (labels) std::memcpy(p + 16, labels + i, 4);
    }
    return dense;
}

std::string unpackCloud(const Cloud2View& in, float* xyz, uint8_t* rgb)
{
    if (in.bigEndian) return "is_bigendian: big-endian point data is not read";
    const Field* f[3] = {find(in.fields, "x"), find(in.fields, "y"), find(in.fields, "z")};
    for (int i = 0; i < 3; ++i) {
        const char* name = i == 0 ? "x" : i == 1 ? "y" : "z";
        if (!f[i]) return fmt::format("fields: no field '{}'", name);
        if (f[i]->type != FieldType::Float32 && f[i]->type != FieldType::Float64)
            return fmt::format("fields: '{}' is of datatype {}, expected FLOAT32 (7) or FLOAT64 (8)", name,
                               int(f[i]->type));
    }
    const Field* colour = find(in.fields, "rgb");
    if (!colour) colour = find(in.fields, "rgba");
    if (colour && colour->type != FieldType::Float32 && colour->type != FieldType::UInt32 &&
        colour->type != FieldType::Int32)
        return fmt::format("fields: '{}' is of datatype {}, expected FLOAT32 (7) or UINT32 (6) packed 0x00RRGGBB",
                           colour->name, int(colour->type));
    for (const Field* g : {f[0], f[1], f[2], colour}) {
        if (g && g->offset + sizeOf(g->type) > in.pointStep)
            return fmt::format("fields: '{}' at offset {} ends past point_step {}", g->name, g->offset, in.pointStep);
    }
    if (in.rowStep < size_t{in.width} * in.pointStep)
        return fmt::format("row_step {} is less than width {} x point_step {}", in.rowStep, in.width, in.pointStep);
    if (in.size < size_t{in.rowStep} * in.height)
        return fmt::format("data holds {} bytes, expected row_step {} x height {} = {}", in.size, in.rowStep, in.height,
                           size_t{in.rowStep} * in.height);
    for (uint32_t r = 0; r < in.height; ++r) {
        const uint8_t* row = in.data + size_t{r} * in.rowStep;
        for (uint32_t c = 0; c < in.width; ++c) {
            const uint8_t* p = row + size_t{c} * in.pointStep;
            const size_t i = size_t{r} * in.width + c;
            for (int k = 0; k < 3; ++k) xyz[3 * i + k] = readCoordinate(p + f[k]->offset, f[k]->type);
            uint32_t packed = 0;
            if (colour) std::memcpy(&packed, p + colour->offset, 4);
            rgb[3 * i] = uint8_t(packed >> 16);
            rgb[3 * i + 1] = uint8_t(packed >> 8);
            rgb[3 * i + 2] = uint8_t(packed);
        }
    }
    return "";
}

std::string cloudFromImages(const ImageView& depth, const ImageView& color, const Intrinsics& k, double depthScale,
                            float* xyz, uint8_t* rgb)
{
    if (depth.width != color.width || depth.height != color.height)
        return fmt::format("depth image {}x{} and colour image {}x{} differ in size (register depth to colour)",
                           depth.width, depth.height, color.width, color.height);
    if (!(k.fx > 0) || !(k.fy > 0)) return fmt::format("intrinsics fx {} fy {}: expected positive focal lengths", k.fx, k.fy);
    const bool mm = depth.encoding == "16UC1" || depth.encoding == "mono16";
    if (!mm && depth.encoding != "32FC1")
        return fmt::format("depth encoding '{}': expected 16UC1, mono16 or 32FC1", depth.encoding);
    if (depth.bigEndian) return "depth image: big-endian data is not read";
    int channels = 0;
    int r = 0, g = 1, b = 2;
    if (color.encoding == "rgb8") channels = 3;
    else if (color.encoding == "bgr8") channels = 3, r = 2, b = 0;
    else if (color.encoding == "rgba8") channels = 4;
    else if (color.encoding == "bgra8") channels = 4, r = 2, b = 0;
    else if (color.encoding == "mono8") channels = 1, r = g = b = 0;
    else return fmt::format("colour encoding '{}': expected rgb8, bgr8, rgba8, bgra8 or mono8", color.encoding);
    const size_t depthBytes = mm ? 2 : 4;
    if (depth.step < depth.width * depthBytes || depth.size < size_t{depth.step} * depth.height)
        return fmt::format("depth image: step {} and {} bytes do not hold {}x{} {}", depth.step, depth.size, depth.width,
                           depth.height, depth.encoding);
    if (color.step < color.width * size_t(channels) || color.size < size_t{color.step} * color.height)
        return fmt::format("colour image: step {} and {} bytes do not hold {}x{} {}", color.step, color.size,
                           color.width, color.height, color.encoding);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (uint32_t v = 0; v < depth.height; ++v) {
        const uint8_t* drow = depth.data + size_t{v} * depth.step;
        const uint8_t* crow = color.data + size_t{v} * color.step;
        for (uint32_t u = 0; u < depth.width; ++u) {
            const size_t i = size_t{v} * depth.width + u;
            double z;
            if (mm) {
                uint16_t d;
                std::memcpy(&d, drow + 2 * size_t{u}, 2);
                z = d ? d * depthScale : std::nan("");
            } else {
                float d;
                std::memcpy(&d, drow + 4 * size_t{u}, 4);
                z = d > 0 ? double(d) : std::nan("");
            }
            if (std::isfinite(z)) {
                // Pinhole back-projection: X = (u - cx) Z / fx, Y = (v - cy) Z / fy.
                xyz[3 * i] = float((u - k.cx) * z / k.fx);
                xyz[3 * i + 1] = float((v - k.cy) * z / k.fy);
                xyz[3 * i + 2] = float(z);
            } else {
                xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = nan;
            }
            const uint8_t* px = crow + size_t{u} * channels;
            rgb[3 * i] = px[r];
            rgb[3 * i + 1] = px[g];
            rgb[3 * i + 2] = px[b];
        }
    }
    return "";
}

}  // namespace smx::ros2_bridge
