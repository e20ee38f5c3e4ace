#include <smx/perception/pcl.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace smx::perception {
namespace {

// Throws when a message field does not hold the number of elements its width x height asks for.
void checkSize(const std::string& field, std::size_t actual, std::size_t expected, uint32_t width, uint32_t height)
{
    if (actual != expected) {
        throw std::invalid_argument("smx::perception: " + field + " has " + std::to_string(actual)
                                    + " elements, expected " + std::to_string(expected) + " for "
                                    + std::to_string(width) + "x" + std::to_string(height) + " points");
    }
}

// Throws when a PCL cloud's point count disagrees with its width x height.
template <typename Point>
std::size_t checkedCount(const pcl::PointCloud<Point>& cloud)
{
    const std::size_t n = std::size_t(cloud.width) * cloud.height;
    if (cloud.points.size() != n) {
        throw std::invalid_argument("smx::perception: pcl cloud has " + std::to_string(cloud.points.size())
                                    + " points, expected width*height = " + std::to_string(cloud.width) + "x"
                                    + std::to_string(cloud.height) + " = " + std::to_string(n));
    }
    return n;
}

void toPclHeader(const msg::Header& in, pcl::PCLHeader& out)
{
    out.frame_id = in.frame_id();
    out.stamp = in.stamp_ns() > 0 ? std::uint64_t(in.stamp_ns()) / 1000 : 0;  // PCL stamps are in us
}

void fromPclHeader(const pcl::PCLHeader& in, msg::Header& out)
{
    out.frame_id(in.frame_id);
    out.stamp_ns(std::int64_t(in.stamp) * 1000);
}

// Message arrays -> points; labels may be null. Returns whether every point is finite.
template <typename Point>
bool copyToPoints(const float* xyz, const std::uint8_t* rgb, const std::uint32_t* labels, std::size_t n,
                  Point* points)
{
    bool dense = true;
    for (std::size_t i = 0; i < n; ++i) {
        Point& p = points[i];
        p.x = xyz[3 * i];
        p.y = xyz[3 * i + 1];
        p.z = xyz[3 * i + 2];
        p.r = rgb[3 * i];
        p.g = rgb[3 * i + 1];
        p.b = rgb[3 * i + 2];
        p.a = 255;
        if constexpr (std::is_same_v<Point, pcl::PointXYZRGBL>) {
            p.label = labels[i];
        }
        dense &= std::isfinite(p.x) & std::isfinite(p.y) & std::isfinite(p.z);
    }
    return dense;
}

// Points -> message arrays (already sized to 3n, 3n and n); labels may be null.
template <typename Point>
void copyFromPoints(const Point* points, std::size_t n, float* xyz, std::uint8_t* rgb, std::uint32_t* labels)
{
    for (std::size_t i = 0; i < n; ++i) {
        const Point& p = points[i];
        xyz[3 * i] = p.x;
        xyz[3 * i + 1] = p.y;
        xyz[3 * i + 2] = p.z;
        rgb[3 * i] = p.r;
        rgb[3 * i + 1] = p.g;
        rgb[3 * i + 2] = p.b;
        if constexpr (std::is_same_v<Point, pcl::PointXYZRGBL>) {
            labels[i] = p.label;
        }
    }
}

// Shared body of the message -> PCL conversions; Msg is PointCloud or LabeledPointCloud.
template <typename Msg, typename Point>
void msgToPcl(const Msg& in, const std::string& type, pcl::PointCloud<Point>& out)
{
    const std::size_t n = std::size_t(in.width()) * in.height();
    checkSize(type + ".xyz", in.xyz().size(), 3 * n, in.width(), in.height());
    checkSize(type + ".rgb", in.rgb().size(), 3 * n, in.width(), in.height());
    const std::uint32_t* labels = nullptr;
    if constexpr (std::is_same_v<Msg, msg::LabeledPointCloud>) {
        checkSize(type + ".labels", in.labels().size(), n, in.width(), in.height());
        labels = in.labels().data();
    }

    toPclHeader(in.header(), out.header);
    out.points.resize(n);
    out.width = in.width();
    out.height = in.height();
    out.is_dense = copyToPoints(in.xyz().data(), in.rgb().data(), labels, n, out.points.data());
}

// Shared body of the PCL -> message conversions; labels are copied only into a LabeledPointCloud.
template <typename Point, typename Msg>
void pclToMsg(const pcl::PointCloud<Point>& in, Msg& out)
{
    const std::size_t n = checkedCount(in);
    fromPclHeader(in.header, out.header());
    out.width(in.width);
    out.height(in.height);
    out.xyz().resize(3 * n);
    out.rgb().resize(3 * n);
    std::uint32_t* labels = nullptr;
    if constexpr (std::is_same_v<Msg, msg::LabeledPointCloud>) {
        out.labels().resize(n);
        labels = out.labels().data();
    }
    copyFromPoints(in.points.data(), n, out.xyz().data(), out.rgb().data(), labels);
}

}  // namespace

void toPcl(const msg::PointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out)
{
    msgToPcl(in, "PointCloud", out);
}

void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in, msg::PointCloud& out)
{
    pclToMsg(in, out);
}

void toPcl(const msg::LabeledPointCloud& in, pcl::PointCloud<pcl::PointXYZRGBL>& out)
{
    msgToPcl(in, "LabeledPointCloud", out);
}

void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBL>& in, msg::LabeledPointCloud& out)
{
    pclToMsg(in, out);
}

void fromPcl(const pcl::PointCloud<pcl::PointXYZRGBA>& in, const std::vector<uint32_t>& labels,
             msg::LabeledPointCloud& out)
{
    const std::size_t n = checkedCount(in);
    if (labels.size() != n) {
        throw std::invalid_argument("smx::perception: labels has " + std::to_string(labels.size())
                                    + " elements, expected one per point = " + std::to_string(n));
    }
    fromPclHeader(in.header, out.header());
    out.width(in.width);
    out.height(in.height);
    out.xyz().resize(3 * n);
    out.rgb().resize(3 * n);
    copyFromPoints(in.points.data(), n, out.xyz().data(), out.rgb().data(), nullptr);
    out.labels() = labels;
}

void toPcl(const msg::LabeledPointCloud& in, pcl::PointCloud<pcl::PointXYZRGBA>& out)
{
    msgToPcl(in, "LabeledPointCloud", out);
}

}  // namespace smx::perception
