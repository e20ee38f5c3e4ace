#include <smx/foxglove.h>

#include <smx/perception/hsv.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>

namespace smx::foxglove {
namespace {

// The types of Foxglove's schemas (foxglove/schemas, OMG IDL), each once; a view's schema text is the
// ones it uses, in this order (a type before its use).
const char* const kTime = R"(  // Seconds and nanoseconds since the Unix epoch.
  struct Time {
    uint32 sec;
    uint32 nsec;
  };
)";
const char* const kNumericType = R"(  enum NumericType {
    UNKNOWN,
    UINT8,
    INT8,
    UINT16,
    INT16,
    UINT32,
    INT32,
    FLOAT32,
    FLOAT64
  };
  // One field of each packed element: its name, byte offset in the element, type (little endian).
  struct PackedElementField {
    string name;
    uint32 offset;
    NumericType type;
  };
)";
const char* const kPose = R"(  struct Vector3 {
    double x;
    double y;
    double z;
  };
  struct Quaternion {
    double x;
    double y;
    double z;
    @default(1.0)
    double w;
  };
  struct Pose {
    Vector3 position;
    Quaternion orientation;
  };
)";
const char* const kPointCloud = R"(  // Points packed in data, point_stride bytes each, laid out as fields says.
  struct PointCloud {
    Time timestamp;
    string frame_id;
    Pose pose;
    uint32 point_stride;
    sequence<PackedElementField> fields;
    sequence<uint8> data;
  };
)";
const char* const kRawImage = R"(  // Rows of step bytes; encoding e.g. rgb8, bgr8, mono8, mono16, 32FC1.
  struct RawImage {
    Time timestamp;
    string frame_id;
    uint32 width;
    uint32 height;
    string encoding;
    uint32 step;
    sequence<uint8> data;
  };
)";
const char* const kPoseInFrame = R"(  struct PoseInFrame {
    Time timestamp;
    string frame_id;
    Pose pose;
  };
)";

std::string moduleText(std::initializer_list<const char*> parts)
{
    std::string s =
        "// Foxglove's schema (foxglove/schemas, OMG IDL), written by smx for its Foxglove views.\nmodule foxglove {\n";
    for (const char* p : parts)
        s += p;
    return s + "};\n";
}

const std::map<std::string, std::string>& schemaTexts()
{
    static const std::map<std::string, std::string> texts{
        {"foxglove::PointCloud", moduleText({kTime, kNumericType, kPose, kPointCloud})},
        {"foxglove::RawImage", moduleText({kTime, kRawImage})},
        {"foxglove::PoseInFrame", moduleText({kTime, kPose, kPoseInFrame})},
    };
    return texts;
}

// NumericType values (the enum's order).
enum NumericType : uint32_t { kUint8 = 1, kUint32 = 5, kFloat32 = 7 };

// XCDR1 little endian: primitives aligned to their size (at most 8) from the end of the 4-byte
// encapsulation header; string = uint32 length with the NUL, bytes, NUL; sequence = uint32 count, items.
class CdrIn
{
  public:
    CdrIn(const uint8_t* data, size_t size) : p_(data), size_(size)
    {
        if (size < 4) fail("shorter than the 4-byte encapsulation header");
        if (data[0] != 0x00 || data[1] != 0x01)
            fail(fmt::format("encapsulation {:02x} {:02x}, not little-endian CDR (00 01)", data[0], data[1]));
        at_ = 4;
    }
    template <class T> T get(const char* what)
    {
        align(sizeof(T));
        need(sizeof(T), what);
        T v;
        std::memcpy(&v, p_ + at_, sizeof(T));
        at_ += sizeof(T);
        return v;
    }
    std::string str(const char* what)
    {
        const uint32_t n = get<uint32_t>(what);
        need(n, what);
        if (n == 0 || p_[at_ + n - 1] != 0) fail(fmt::format("{}: string without its terminating NUL", what));
        std::string s(reinterpret_cast<const char*>(p_ + at_), n - 1);
        at_ += n;
        return s;
    }
    // A sequence of T: its count and where its items start (aligned); the items are skipped.
    template <class T> std::pair<uint32_t, const uint8_t*> seq(const char* what)
    {
        const uint32_t n = get<uint32_t>(what);
        if (n > 0) align(sizeof(T));
        need(uint64_t(n) * sizeof(T), what);
        const uint8_t* items = p_ + at_;
        at_ += size_t(n) * sizeof(T);
        return {n, items};
    }
    [[noreturn]] void fail(const std::string& what) const { throw ConvertError(what); }

  private:
    void align(size_t n)
    {
        const size_t off = at_ - 4;
        at_ += (n - off % n) % n;
    }
    void need(uint64_t n, const char* what) const
    {
        if (at_ > size_ || n > size_ - at_)
            fail(fmt::format("{}: needs {} bytes at offset {}, the message has {}", what, n, at_, size_));
    }
    const uint8_t* p_;
    size_t size_;
    size_t at_ = 0;
};

class CdrOut
{
  public:
    explicit CdrOut(size_t reserve)
    {
        b.reserve(reserve);
        b.insert(b.end(), {0x00, 0x01, 0x00, 0x00});
    }
    template <class T> void put(T v)
    {
        align(sizeof(T));
        const size_t at = b.size();
        b.resize(at + sizeof(T));
        std::memcpy(b.data() + at, &v, sizeof(T));
    }
    void str(const std::string& s)
    {
        put<uint32_t>(uint32_t(s.size() + 1));
        b.insert(b.end(), s.begin(), s.end());
        b.push_back(0);
    }
    // Room for n bytes at the end; returns where they start.
    uint8_t* grow(size_t n)
    {
        const size_t at = b.size();
        b.resize(at + n);
        return b.data() + at;
    }
    std::vector<uint8_t> b;

  private:
    void align(size_t n)
    {
        const size_t off = b.size() - 4;
        b.resize(b.size() + (n - off % n) % n, 0);
    }
};

struct Header
{
    int64_t stampNs = 0;
    std::string frameId;
};

Header readHeader(CdrIn& in)
{
    Header h;
    in.str("header.source");
    in.get<uint64_t>("header.seq");
    h.stampNs = in.get<int64_t>("header.stamp_ns");
    h.frameId = in.str("header.frame_id");
    return h;
}

// foxglove::Time from header.stamp_ns; a stamp before the epoch becomes 0.
void putTimeAndFrame(CdrOut& out, const Header& h)
{
    const int64_t ns = std::max<int64_t>(h.stampNs, 0);
    out.put<uint32_t>(uint32_t(ns / 1000000000));
    out.put<uint32_t>(uint32_t(ns % 1000000000));
    out.str(h.frameId);
}

void putPose(CdrOut& out, const double (&p)[7])
{
    for (double v : p)
        out.put<double>(v);
}

void putField(CdrOut& out, const char* name, uint32_t offset, NumericType type)
{
    out.str(name);
    out.put<uint32_t>(offset);
    out.put<uint32_t>(type);
}

std::vector<uint8_t> cloud(CdrIn& in, bool labeled, CloudCounts* counts)
{
    const Header h = readHeader(in);
    const uint32_t width = in.get<uint32_t>("width"), height = in.get<uint32_t>("height");
    const uint64_t n = uint64_t(width) * height;
    const auto [nxyz, xyz] = in.seq<float>("xyz");
    const auto [nrgb, rgb] = in.seq<uint8_t>("rgb");
    if (nxyz != 3 * n) in.fail(fmt::format("xyz has {} floats, 3 * width * height is {}", nxyz, 3 * n));
    if (nrgb != 3 * n) in.fail(fmt::format("rgb has {} bytes, 3 * width * height is {}", nrgb, 3 * n));
    const uint8_t* labels = nullptr;
    if (labeled) {
        const auto [nl, l] = in.seq<uint32_t>("labels");
        if (nl != n) in.fail(fmt::format("labels has {} entries, width * height is {}", nl, n));
        labels = l;
    }
    // Point layout: x, y, z FLOAT32; red, green, blue, alpha UINT8; (labeled) label UINT32.
    const uint32_t stride = labeled ? 20 : 16;
    CdrOut out(64 + h.frameId.size() + n * stride);
    putTimeAndFrame(out, h);
    putPose(out, {0, 0, 0, 0, 0, 0, 1});
    out.put<uint32_t>(stride);
    out.put<uint32_t>(labeled ? 8 : 7);
    putField(out, "x", 0, kFloat32);
    putField(out, "y", 4, kFloat32);
    putField(out, "z", 8, kFloat32);
    putField(out, "red", 12, kUint8);
    putField(out, "green", 13, kUint8);
    putField(out, "blue", 14, kUint8);
    putField(out, "alpha", 15, kUint8);
    if (labeled) putField(out, "label", 16, kUint32);
    out.put<uint32_t>(0); // data's length, set below
    const size_t lengthAt = out.b.size() - 4;
    uint8_t* d = out.grow(size_t(n) * stride);
    uint8_t* const start = d;
    for (uint64_t i = 0; i < n; ++i) {
        float p[3];
        std::memcpy(p, xyz + 12 * i, 12);
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) continue;
        std::memcpy(d, p, 12);
        uint32_t label = 0;
        if (labels) std::memcpy(&label, labels + 4 * i, 4);
        if (labels && label != 0) {
            const Rgb c = labelColour(label);
            d[12] = c.r, d[13] = c.g, d[14] = c.b;
        } else if (labels) {
            d[12] = d[13] = d[14] = 128;
        } else {
            std::memcpy(d + 12, rgb + 3 * i, 3);
        }
        d[15] = 255;
        if (labels) std::memcpy(d + 16, &label, 4);
        d += stride;
    }
    const uint32_t bytes = uint32_t(d - start);
    out.b.resize(size_t(start - out.b.data()) + bytes);
    std::memcpy(out.b.data() + lengthAt, &bytes, 4);
    if (counts) counts->points = n, counts->dropped = n - bytes / stride;
    return std::move(out.b);
}

std::vector<uint8_t> image(CdrIn& in)
{
    const Header h = readHeader(in);
    const uint32_t width = in.get<uint32_t>("width"), height = in.get<uint32_t>("height");
    const std::string encoding = in.str("encoding");
    const uint32_t step = in.get<uint32_t>("step");
    const auto [n, data] = in.seq<uint8_t>("data");
    if (uint64_t(n) < uint64_t(step) * height)
        in.fail(fmt::format("data has {} bytes, step * height is {}", n, uint64_t(step) * height));
    CdrOut out(64 + h.frameId.size() + encoding.size() + n);
    putTimeAndFrame(out, h);
    out.put<uint32_t>(width);
    out.put<uint32_t>(height);
    out.str(encoding);
    out.put<uint32_t>(step);
    out.put<uint32_t>(n);
    std::memcpy(out.grow(n), data, n);
    return std::move(out.b);
}

// A Pose (position x, y, z; orientation x, y, z, w; doubles) where the reader stands.
void readPose(CdrIn& in, double (&p)[7])
{
    static const char* const names[7] = {"position.x",    "position.y",    "position.z",   "orientation.x",
                                         "orientation.y", "orientation.z", "orientation.w"};
    for (int i = 0; i < 7; ++i)
        p[i] = in.get<double>(names[i]);
}

std::vector<uint8_t> poseInFrame(const Header& h, const double (&p)[7])
{
    CdrOut out(128 + h.frameId.size());
    putTimeAndFrame(out, h);
    putPose(out, p);
    return std::move(out.b);
}

} // namespace

std::string viewSchemaName(const std::string& smxType)
{
    if (smxType == "smx::msg::PointCloud" || smxType == "smx::msg::LabeledPointCloud") return "foxglove::PointCloud";
    if (smxType == "smx::msg::Image") return "foxglove::RawImage";
    if (smxType == "smx::msg::HandPose" || smxType == "smx::msg::ObjectPose") return "foxglove::PoseInFrame";
    return "";
}

const std::string& viewSchemaText(const std::string& schemaName)
{
    auto it = schemaTexts().find(schemaName);
    if (it == schemaTexts().end()) throw ConvertError("no Foxglove view schema named '" + schemaName + "'");
    return it->second;
}

std::string viewTopic(const std::string& smxTopic)
{
    return smxTopic + kViewTopicSuffix;
}

bool isViewChannel(const mcap::Channel& channel, const std::string& schemaName)
{
    return channel.metadata.count(kViewOfKey) || schemaName.rfind("foxglove::", 0) == 0;
}

std::vector<uint8_t> convert(const std::string& smxType, const uint8_t* cdr, size_t size, CloudCounts* counts)
{
    CdrIn in(cdr, size);
    if (smxType == "smx::msg::PointCloud") return cloud(in, false, counts);
    if (smxType == "smx::msg::LabeledPointCloud") return cloud(in, true, counts);
    if (smxType == "smx::msg::Image") return image(in);
    double pose[7];
    if (smxType == "smx::msg::HandPose") { // the palm
        const Header h = readHeader(in);
        readPose(in, pose);
        return poseInFrame(h, pose);
    }
    if (smxType == "smx::msg::ObjectPose") { // the placement
        const Header h = readHeader(in);
        in.get<uint32_t>("object_id");
        readPose(in, pose);
        return poseInFrame(h, pose);
    }
    throw ConvertError(smxType + " has no Foxglove view");
}

Rgb labelColour(uint32_t label)
{
    if (label == 0) return {128, 128, 128};
    // Hue in golden-ratio steps, saturation high, so that every label stands out from grey; the value
    // changes every 256 labels, so that the first 1024 labels have 1024 colours.
    static const double kValues[4] = {0.95, 0.7, 0.85, 0.6};
    const auto c = perception::hsvToRgb(perception::labelHue(label), 0.85, kValues[(label / 256) % 4]);
    return {c[0], c[1], c[2]};
}

std::optional<uint16_t> ViewChannels::add(const std::string& smxTopic, const std::string& smxType)
{
    const std::string schema = viewSchemaName(smxType);
    if (schema.empty()) return std::nullopt;
    auto s = schemas_.find(schema);
    if (s == schemas_.end())
        s = schemas_.emplace(schema, writer_.addSchema(schema, "omgidl", viewSchemaText(schema))).first;
    return writer_.addChannel(s->second, viewTopic(smxTopic), "cdr", {{kViewOfKey, smxTopic}});
}

} // namespace smx::foxglove
