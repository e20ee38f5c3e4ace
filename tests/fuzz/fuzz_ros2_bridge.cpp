// Fuzz target: what another vendor's ROS 2 camera driver can send the Ros2Bridge. The first byte
// picks the input:
//   0  a sensor_msgs/PointCloud2 as CDR (encapsulation first), deserialized as Fast DDS would, then
//      read by the bridge (readCloud2: checked, then unpacked)
//   1  a depth Image, a colour Image and a CameraInfo as CDR, each preceded by its length (4 bytes,
//      little endian; the CameraInfo takes the rest), then paired (readImages)
//   2  a PointCloud2's fields straight from the bytes (no CDR): the layout rules and the unpacking
//   3  a depth and colour image pair and intrinsics straight from the bytes
// A refused sample must name its kind and what is wrong; nothing may crash or read out of bounds
// (the data is always in a buffer of exactly its size, for ASan). SMX_FUZZ_PRINT=1 prints each verdict.
#include "ros2_input.h"

#include <sensor_msgsPubSubTypes.h>
#include <smx/msg/registry_impl.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace {

using namespace smx::ros2_bridge;

// Reads little-endian integers from the front of the input; zero past its end.
struct Bytes
{
    const uint8_t* p;
    size_t n;
    template <class T> T take()
    {
        T v{};
        const size_t k = std::min(sizeof(T), n);
        std::memcpy(&v, p, k);
        p += k;
        n -= k;
        return v;
    }
    std::vector<uint8_t> rest(size_t max)
    {
        const size_t k = std::min(max, n);
        std::vector<uint8_t> out(p, p + k);
        p += k;
        n -= k;
        return out;
    }
};

void expectNamed(const Problem& p)
{
    static const bool print = std::getenv("SMX_FUZZ_PRINT") != nullptr; // to read what a corpus gives
    if (print)
        std::fprintf(stderr, "  %s%s%s\n", p.ok() ? "read" : p.kind.c_str(), p.ok() ? "" : ": ", p.detail.c_str());
    if (!p.ok() && p.detail.empty()) __builtin_trap(); // every refusal says what is wrong
}

template <class PubSub, class Message> bool deserialize(const std::vector<uint8_t>& bytes, Message& m)
{
    static smx::msg::GuardedPubSub<PubSub> type; // as the bridge's readers deserialize
    eprosima::fastrtps::rtps::SerializedPayload_t payload(uint32_t(bytes.size()));
    if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
    payload.length = uint32_t(bytes.size());
    return type.deserialize(&payload, &m);
}

void cdrCloud(Bytes in)
{
    ros_sensor::PointCloud2_ m;
    if (!deserialize<ros_sensor::PointCloud2_PubSubType>(in.rest(in.n), m)) return;
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
    const Problem p = readCloud2(m, xyz, rgb);
    expectNamed(p);
    if (p.ok() && (xyz.size() != 3 * size_t{m.width()} * m.height() || rgb.size() != xyz.size())) __builtin_trap();
}

void cdrImages(Bytes in)
{
    ros_sensor::Image_ depth, colour;
    ros_sensor::CameraInfo_ info;
    const auto d = in.rest(in.take<uint32_t>());
    const auto c = in.rest(in.take<uint32_t>());
    if (!deserialize<ros_sensor::Image_PubSubType>(d, depth) || !deserialize<ros_sensor::Image_PubSubType>(c, colour) ||
        !deserialize<ros_sensor::CameraInfo_PubSubType>(in.rest(in.n), info))
        return;
    expectNamed(checkImage(viewOf(depth), true));
    expectNamed(checkImage(viewOf(colour), false));
    const Intrinsics k = intrinsicsOf(info);
    expectNamed(checkIntrinsics(k));
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
    expectNamed(readImages(depth, colour, k, 0.001, xyz, rgb));
}

void rawCloud(Bytes in)
{
    static const char* names[] = {"x", "y", "z", "rgb", "rgba", "label", "intensity", ""};
    Cloud2View v;
    v.width = in.take<uint16_t>();
    v.height = in.take<uint8_t>();
    v.pointStep = in.take<uint8_t>();
    v.rowStep = in.take<uint16_t>();
    v.bigEndian = in.take<uint8_t>() == 1;
    const unsigned fields = in.take<uint8_t>() % 80;
    for (unsigned i = 0; i < fields; ++i) {
        Field f;
        f.name = names[in.take<uint8_t>() % 8];
        f.offset = in.take<uint8_t>();
        f.type = FieldType(in.take<uint8_t>() % 10);
        f.count = in.take<uint8_t>() % 4;
        v.fields.push_back(f);
    }
    const std::vector<uint8_t> data = in.rest(in.n); // exactly its size
    v.data = data.data();
    v.size = data.size();
    const Problem p = checkCloud2(v);
    expectNamed(p);
    if (!p.ok()) return;
    std::vector<float> xyz(3 * size_t{v.width} * v.height);
    std::vector<uint8_t> rgb(xyz.size());
    if (!unpackCloud(v, xyz.data(), rgb.data()).empty()) __builtin_trap(); // checked readable above
}

void rawImages(Bytes in)
{
    static const char* depthEncodings[] = {"16UC1", "mono16", "32FC1", "rgb8"};
    static const char* colourEncodings[] = {"rgb8", "bgr8", "rgba8", "bgra8", "mono8", "16UC1"};
    ImageView d, c;
    d.width = c.width = in.take<uint8_t>();
    d.height = c.height = in.take<uint8_t>();
    if (in.take<uint8_t>() & 1) c.height = in.take<uint8_t>();
    d.step = in.take<uint16_t>();
    c.step = in.take<uint16_t>();
    d.encoding = depthEncodings[in.take<uint8_t>() % 4];
    c.encoding = colourEncodings[in.take<uint8_t>() % 6];
    Intrinsics k;
    k.fx = in.take<float>();
    k.fy = in.take<float>();
    k.cx = in.take<float>();
    k.cy = in.take<float>();
    const std::vector<uint8_t> depth = in.rest(in.take<uint16_t>());
    const std::vector<uint8_t> colour = in.rest(in.n);
    d.data = depth.data();
    d.size = depth.size();
    c.data = colour.data();
    c.size = colour.size();
    const Problem p = checkImages(d, c, k);
    expectNamed(p);
    if (!p.ok()) return;
    std::vector<float> xyz(3 * size_t{d.width} * d.height);
    std::vector<uint8_t> rgb(xyz.size());
    if (!cloudFromImages(d, c, k, 0.001, xyz.data(), rgb.data()).empty()) __builtin_trap();
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    if (size < 1) return 0;
    const Bytes in{data + 1, size - 1};
    switch (data[0] % 4) {
    case 0:
        cdrCloud(in);
        break;
    case 1:
        cdrImages(in);
        break;
    case 2:
        rawCloud(in);
        break;
    default:
        rawImages(in);
        break;
    }
    return 0;
}
