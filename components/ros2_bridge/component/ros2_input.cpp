#include "ros2_input.h"

#include <fmt/format.h>

namespace smx::ros2_bridge {

Cloud2View viewOf(const ros_sensor::PointCloud2_& m)
{
    Cloud2View v;
    v.width = m.width();
    v.height = m.height();
    // At most one past the limit: checkCloud2 refuses that many, and a stranger's million fields cost nothing.
    for (const auto& f : m.fields()) {
        if (v.fields.size() > kMaxFields) break;
        v.fields.push_back({f.name(), f.offset(), FieldType(f.datatype()), f.count()});
    }
    v.bigEndian = m.is_bigendian();
    v.pointStep = m.point_step();
    v.rowStep = m.row_step();
    v.data = m.data().data();
    v.size = m.data().size();
    return v;
}

ImageView viewOf(const ros_sensor::Image_& m)
{
    return ImageView{m.width(),       m.height(),     m.step(), m.encoding(), m.is_bigendian() != 0,
                     m.data().data(), m.data().size()};
}

Intrinsics intrinsicsOf(const ros_sensor::CameraInfo_& m)
{
    return Intrinsics{m.k()[0], m.k()[4], m.k()[2], m.k()[5]};
}

Problem readCloud2(const ros_sensor::PointCloud2_& m, std::vector<float>& xyz, std::vector<uint8_t>& rgb)
{
    const Cloud2View v = viewOf(m);
    if (Problem p = checkCloud2(v); !p.ok()) return p;
    const size_t n = size_t{v.width} * v.height;
    xyz.resize(3 * n);
    rgb.resize(3 * n);
    if (std::string error = unpackCloud(v, xyz.data(), rgb.data()); !error.empty()) return {"layout", error};
    return {};
}

Problem readImages(const ros_sensor::Image_& depth, const ros_sensor::Image_& color, const Intrinsics& k,
                   double depthScale, std::vector<float>& xyz, std::vector<uint8_t>& rgb)
{
    const ImageView d = viewOf(depth), c = viewOf(color);
    if (Problem p = checkImages(d, c, k); !p.ok()) return p;
    const size_t n = size_t{d.width} * d.height;
    xyz.resize(3 * n);
    rgb.resize(3 * n);
    if (std::string error = cloudFromImages(d, c, k, depthScale, xyz.data(), rgb.data()); !error.empty())
        return {"layout", error};
    return {};
}

bool Refusals::count(const std::string& kind)
{
    std::lock_guard<std::mutex> lock(mutex_);
    ++total_;
    return ++byKind_[kind] == 1;
}

uint64_t Refusals::total() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return total_;
}

std::string Refusals::kinds() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    std::string s;
    for (const auto& [kind, n] : byKind_)
        s += fmt::format("{}{}: {}", s.empty() ? "" : ", ", kind, n);
    return s;
}

} // namespace smx::ros2_bridge
