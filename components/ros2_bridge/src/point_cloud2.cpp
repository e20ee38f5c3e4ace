#include <smx/ros2_bridge/point_cloud2.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace smx::ros2_bridge {
namespace {

size_t sizeOf(FieldType t)
{
    switch (t) {
    case FieldType::Int8:
    case FieldType::UInt8:
        return 1;
    case FieldType::Int16:
    case FieldType::UInt16:
        return 2;
    case FieldType::Int32:
    case FieldType::UInt32:
    case FieldType::Float32:
        return 4;
    case FieldType::Float64:
        return 8;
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

} // namespace

std::vector<Field> smxLayout(bool labels)
{
    std::vector<Field> f = {{"x", 0, FieldType::Float32, 1},
                            {"y", 4, FieldType::Float32, 1},
                            {"z", 8, FieldType::Float32, 1},
                            {"rgb", 12, FieldType::Float32, 1}};
    if (labels) f.push_back({"label", 16, FieldType::UInt32, 1});
    return f;
}

uint32_t pointStep(bool labels)
{
    return labels ? 20 : 16;
}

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

Problem checkCloud2(const Cloud2View& in)
{
    if (in.bigEndian) return {"is_bigendian", "is_bigendian: big-endian point data is not read"};
    if (in.fields.size() > kMaxFields)
        return {"too many fields", fmt::format("fields: {} fields, at most {} are read", in.fields.size(), kMaxFields)};
    for (const Field& g : in.fields)
        if (sizeOf(g.type) == 0)
            return {"field datatype", fmt::format("fields: '{}' is of datatype {}, not a PointField datatype (1..8)",
                                                  g.name, int(g.type))};
    const Field* f[3] = {find(in.fields, "x"), find(in.fields, "y"), find(in.fields, "z")};
    for (int i = 0; i < 3; ++i) {
        const char* name = i == 0 ? "x" : i == 1 ? "y" : "z";
        if (!f[i]) return {"xyz fields", fmt::format("fields: no field '{}'", name)};
        if (f[i]->type != FieldType::Float32 && f[i]->type != FieldType::Float64)
            return {"xyz fields", fmt::format("fields: '{}' is of datatype {}, expected FLOAT32 (7) or FLOAT64 (8)",
                                              name, int(f[i]->type))};
    }
    const Field* colour = find(in.fields, "rgb");
    if (!colour) colour = find(in.fields, "rgba");
    if (colour && colour->type != FieldType::Float32 && colour->type != FieldType::UInt32 &&
        colour->type != FieldType::Int32)
        return {"colour field",
                fmt::format("fields: '{}' is of datatype {}, expected FLOAT32 (7) or UINT32 (6) packed 0x00RRGGBB",
                            colour->name, int(colour->type))};
    // Every field's bytes: [offset, offset + size x count) (count 0 taken as 1), inside point_step,
    // none shared with another field.
    std::vector<std::pair<uint64_t, uint64_t>> spans;
    for (const Field& g : in.fields) {
        const uint64_t end = uint64_t{g.offset} + sizeOf(g.type) * std::max<uint64_t>(g.count, 1);
        if (end > in.pointStep)
            return {"field past point_step",
                    g.count > 1 ? fmt::format("fields: '{}' at offset {} ({} x {} bytes) ends past point_step {}",
                                              g.name, g.offset, g.count, sizeOf(g.type), in.pointStep)
                                : fmt::format("fields: '{}' at offset {} ends past point_step {}", g.name, g.offset,
                                              in.pointStep)};
        spans.emplace_back(g.offset, end);
    }
    std::vector<size_t> order(spans.size());
    for (size_t i = 0; i < order.size(); ++i)
        order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return spans[a] < spans[b]; });
    for (size_t i = 1; i < order.size(); ++i) {
        const size_t a = order[i - 1], b = order[i];
        if (spans[b].first < spans[a].second)
            return {"fields overlap", fmt::format("fields: '{}' (bytes {}..{}) and '{}' (bytes {}..{}) overlap",
                                                  in.fields[a].name, spans[a].first, spans[a].second - 1,
                                                  in.fields[b].name, spans[b].first, spans[b].second - 1)};
    }
    // Each side too: an empty cloud of 2^31 rows is no cloud either (and a loop over its rows is long).
    if (uint64_t{in.width} * in.height > kMaxPoints || in.width > kMaxPoints || in.height > kMaxPoints)
        return {"points",
                fmt::format("width {} x height {} points, at most {} are read", in.width, in.height, kMaxPoints)};
    if (in.rowStep < uint64_t{in.width} * in.pointStep)
        return {"row_step",
                fmt::format("row_step {} is less than width {} x point_step {}", in.rowStep, in.width, in.pointStep)};
    if (in.size != uint64_t{in.rowStep} * in.height || (in.size > 0 && !in.data))
        return {"data size", fmt::format("data holds {} bytes, expected row_step {} x height {} = {}", in.size,
                                         in.rowStep, in.height, uint64_t{in.rowStep} * in.height)};
    return {};
}

std::string unpackCloud(const Cloud2View& in, float* xyz, uint8_t* rgb)
{
    if (const Problem p = checkCloud2(in); !p.ok()) return p.detail;
    const Field* f[3] = {find(in.fields, "x"), find(in.fields, "y"), find(in.fields, "z")};
    const Field* colour = find(in.fields, "rgb");
    if (!colour) colour = find(in.fields, "rgba");
    if (in.width == 0) return "";
    for (uint32_t r = 0; r < in.height; ++r) {
        const uint8_t* row = in.data + size_t{r} * in.rowStep;
        for (uint32_t c = 0; c < in.width; ++c) {
            const uint8_t* p = row + size_t{c} * in.pointStep;
            const size_t i = size_t{r} * in.width + c;
            for (int k = 0; k < 3; ++k)
                xyz[3 * i + k] = readCoordinate(p + f[k]->offset, f[k]->type);
            uint32_t packed = 0;
            if (colour) std::memcpy(&packed, p + colour->offset, 4);
            rgb[3 * i] = uint8_t(packed >> 16);
            rgb[3 * i + 1] = uint8_t(packed >> 8);
            rgb[3 * i + 2] = uint8_t(packed);
        }
    }
    return "";
}

namespace {

// Bytes per pixel and the channel order of a colour encoding; 0 when not read.
struct ColourLayout
{
    int channels = 0;
    int r = 0, g = 1, b = 2;
};

ColourLayout colourLayout(const std::string& encoding)
{
    if (encoding == "rgb8") return {3, 0, 1, 2};
    if (encoding == "bgr8") return {3, 2, 1, 0};
    if (encoding == "rgba8") return {4, 0, 1, 2};
    if (encoding == "bgra8") return {4, 2, 1, 0};
    if (encoding == "mono8") return {1, 0, 0, 0};
    return {};
}

bool millimetres(const std::string& encoding)
{
    return encoding == "16UC1" || encoding == "mono16";
}

} // namespace

Problem checkImage(const ImageView& image, bool depth)
{
    const char* which = depth ? "depth" : "colour";
    size_t bytes = 0;
    if (depth) {
        if (!millimetres(image.encoding) && image.encoding != "32FC1")
            return {"encoding", fmt::format("depth encoding '{}': expected 16UC1, mono16 or 32FC1", image.encoding)};
        if (image.bigEndian) return {"is_bigendian", "depth image: big-endian data is not read"};
        bytes = millimetres(image.encoding) ? 2 : 4;
    } else {
        bytes = size_t(colourLayout(image.encoding).channels);
        if (bytes == 0)
            return {"encoding",
                    fmt::format("colour encoding '{}': expected rgb8, bgr8, rgba8, bgra8 or mono8", image.encoding)};
    }
    if (image.width > kMaxImageSide || image.height > kMaxImageSide)
        return {"image size", fmt::format("{} image: {}x{}, at most {} px a side are read", which, image.width,
                                          image.height, kMaxImageSide)};
    if (image.step < uint64_t{image.width} * bytes)
        return {"step", fmt::format("{} image: step {} is less than width {} x {} bytes ({})", which, image.step,
                                    image.width, bytes, image.encoding)};
    if (image.size != uint64_t{image.step} * image.height || (image.size > 0 && !image.data))
        return {"data size", fmt::format("{} image: step {} x height {} = {} bytes, data holds {}", which, image.step,
                                         image.height, uint64_t{image.step} * image.height, image.size)};
    return {};
}

Problem checkIntrinsics(const Intrinsics& k)
{
    if (!(k.fx > 0) || !(k.fy > 0) || !std::isfinite(k.fx) || !std::isfinite(k.fy) || !std::isfinite(k.cx) ||
        !std::isfinite(k.cy))
        return {"k", fmt::format("intrinsics fx {} fy {} cx {} cy {}: expected positive focal lengths and a finite "
                                 "centre (CameraInfo k: fx 0 cx / 0 fy cy / 0 0 1)",
                                 k.fx, k.fy, k.cx, k.cy)};
    return {};
}

Problem checkImages(const ImageView& depth, const ImageView& color, const Intrinsics& k)
{
    if (depth.width != color.width || depth.height != color.height)
        return {"image sizes differ",
                fmt::format("depth image {}x{} and colour image {}x{} differ in size (register depth to colour)",
                            depth.width, depth.height, color.width, color.height)};
    if (Problem p = checkImage(depth, true); !p.ok()) return p;
    if (Problem p = checkImage(color, false); !p.ok()) return p;
    return checkIntrinsics(k);
}

std::string cloudFromImages(const ImageView& depth, const ImageView& color, const Intrinsics& k, double depthScale,
                            float* xyz, uint8_t* rgb)
{
    if (const Problem p = checkImages(depth, color, k); !p.ok()) return p.detail;
    const bool mm = millimetres(depth.encoding);
    const ColourLayout layout = colourLayout(color.encoding);
    const int channels = layout.channels, r = layout.r, g = layout.g, b = layout.b;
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

} // namespace smx::ros2_bridge
