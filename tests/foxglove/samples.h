// smx messages for the Foxglove view tests, as the CDR `smx record` stores (the generated types'
// serializer, 4-byte encapsulation first): a cloud with NaN and infinite points, a labeled cloud,
// an image, a hand pose and an object pose, each with a known header.
#pragma once

#include <smx/msg/types.h>

#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace smx::foxglove::testing {

inline constexpr int64_t kStampNs = 1700000000123456789;

template <class T> std::vector<uint8_t> cdrOf(const T& sample)
{
    std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type(msg::typeOf<T>().makeTopicType());
    void* data = const_cast<T*>(&sample);
    eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(data)());
    if (!type->serialize(data, &payload)) throw std::runtime_error("cannot serialize the sample");
    return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

template <class T> void setHeader(T& m, uint64_t seq, const char* frame)
{
    m.header().source("foxglove_test");
    m.header().seq(seq);
    m.header().stamp_ns(kStampNs + int64_t(seq));
    m.header().frame_id(frame);
}

// width x height points; point i at (i, 2i, 3i) cm with colour (i, 2i, 3i) mod 256; every 5th point
// has a NaN coordinate (x, y or z in turn), every 7th an infinite one (when not a 5th).
inline bool invalidPoint(size_t i)
{
    return i % 5 == 0 || i % 7 == 0;
}

template <class Cloud> void fillCloud(Cloud& c, uint32_t width, uint32_t height)
{
    c.width(width);
    c.height(height);
    const size_t n = size_t(width) * height;
    std::vector<float> xyz(3 * n);
    std::vector<uint8_t> rgb(3 * n);
    for (size_t i = 0; i < n; ++i) {
        for (size_t k = 0; k < 3; ++k) {
            xyz[3 * i + k] = 0.01f * float(i * (k + 1));
            rgb[3 * i + k] = uint8_t(i * (k + 1));
        }
        if (i % 5 == 0)
            xyz[3 * i + (i / 5) % 3] = std::numeric_limits<float>::quiet_NaN();
        else if (i % 7 == 0)
            xyz[3 * i + 2] = -std::numeric_limits<float>::infinity();
    }
    c.xyz(xyz);
    c.rgb(rgb);
}

inline msg::PointCloud cloud(uint64_t seq = 1, uint32_t width = 8, uint32_t height = 4)
{
    msg::PointCloud c;
    setHeader(c, seq, "camera");
    fillCloud(c, width, height);
    return c;
}

// Labels 0 to 10: point i has (3 i) mod 11, so that label 0 falls on valid points too (11, 22, ...).
inline msg::LabeledPointCloud labeledCloud(uint64_t seq = 1, uint32_t width = 8, uint32_t height = 4)
{
    msg::LabeledPointCloud c;
    setHeader(c, seq, "camera");
    fillCloud(c, width, height);
    std::vector<uint32_t> labels(size_t(width) * height);
    for (size_t i = 0; i < labels.size(); ++i)
        labels[i] = uint32_t(3 * i % 11);
    c.labels(labels);
    return c;
}

inline msg::Image image(uint64_t seq = 1)
{
    msg::Image m;
    setHeader(m, seq, "camera");
    m.width(4);
    m.height(3);
    m.encoding("rgb8");
    m.step(12);
    std::vector<uint8_t> data(36);
    for (size_t i = 0; i < data.size(); ++i)
        data[i] = uint8_t(7 * i);
    m.data(data);
    return m;
}

inline msg::Pose pose(double base)
{
    msg::Pose p;
    p.position().x(base + 0.1);
    p.position().y(base + 0.2);
    p.position().z(base + 0.3);
    p.orientation().x(0.5);
    p.orientation().y(-0.5);
    p.orientation().z(0.5);
    p.orientation().w(-0.5);
    return p;
}

inline msg::HandPose handPose(uint64_t seq = 1)
{
    msg::HandPose h;
    setHeader(h, seq, "world");
    h.palm(pose(1));
    std::vector<msg::Vector3> tips(5);
    for (size_t i = 0; i < tips.size(); ++i)
        tips[i].x(double(i));
    h.fingertips(tips);
    return h;
}

inline msg::ObjectPose objectPose(uint64_t seq = 1)
{
    msg::ObjectPose o;
    setHeader(o, seq, "world");
    o.object_id(3);
    o.placement(pose(2));
    o.centre().x(9);
    o.extent().y(8);
    o.inlier_fraction(0.5);
    return o;
}

} // namespace smx::foxglove::testing
