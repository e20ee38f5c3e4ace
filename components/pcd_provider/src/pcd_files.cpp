#include <smx/pcd_provider/pcd_files.h>

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace smx::pcd_provider {

namespace fs = std::filesystem;

std::vector<std::string> listPcdFiles(const std::string& pattern)
{
    std::vector<std::string> files;
    std::error_code ec;
    if (fs::is_directory(pattern, ec)) {
        for (const auto& e : fs::directory_iterator(pattern, ec))
            if (e.is_regular_file() && e.path().extension() == ".pcd") files.push_back(e.path().string());
        if (files.empty()) throw std::runtime_error("PCD folder '" + pattern + "' holds no .pcd file");
    } else if (fs::exists(pattern, ec)) {
        files.push_back(pattern);
    } else {
        glob_t g{};
        if (glob(pattern.c_str(), 0, nullptr, &g) == 0)
            for (size_t i = 0; i < g.gl_pathc; ++i)
                if (fs::is_regular_file(g.gl_pathv[i], ec)) files.push_back(g.gl_pathv[i]);
        globfree(&g);
        if (files.empty())
            throw std::runtime_error("PCD path '" + pattern + "': no such file, folder or matching file");
    }
    std::sort(files.begin(), files.end());
    return files;
}

namespace {

bool hasField(const pcl::PCLPointCloud2& c, const std::string& name)
{
    return std::any_of(c.fields.begin(), c.fields.end(), [&](const pcl::PCLPointField& f) { return f.name == name; });
}

} // namespace

bool loadPcd(const std::string& path, pcl::PointCloud<pcl::PointXYZRGBA>& out, std::vector<uint32_t>* labels)
{
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw std::runtime_error("PCD file '" + path + "' does not exist");
    pcl::PCLPointCloud2 blob;
    pcl::PCDReader reader;
    // The header first: PCL 1.13's read() crashes on a file whose header has no FIELDS line.
    if (reader.readHeader(path, blob) < 0 || blob.fields.empty())
        throw std::runtime_error("PCD file '" + path + "' is malformed (no valid PCD header)");
    if (!hasField(blob, "x") || !hasField(blob, "y") || !hasField(blob, "z"))
        throw std::runtime_error("PCD file '" + path + "' has no x, y, z fields");
    if (std::size_t(blob.width) * blob.height == 0) throw std::runtime_error("PCD file '" + path + "' holds no points");
    if (reader.read(path, blob) < 0) throw std::runtime_error("PCD file '" + path + "' is malformed or truncated");
    if (hasField(blob, "rgba")) {
        pcl::fromPCLPointCloud2(blob, out);
    } else if (hasField(blob, "rgb")) {
        pcl::PointCloud<pcl::PointXYZRGB> rgb;
        pcl::fromPCLPointCloud2(blob, rgb);
        pcl::copyPointCloud(rgb, out);
    } else {
        pcl::PointCloud<pcl::PointXYZ> xyz;
        pcl::fromPCLPointCloud2(blob, xyz);
        pcl::copyPointCloud(xyz, out);
        for (auto& p : out)
            p.r = p.g = p.b = 128;
    }
    for (auto& p : out)
        p.a = 255;
    if (labels) labels->clear();
    if (!labels || !hasField(blob, "label")) return false;
    pcl::PointCloud<pcl::Label> l;
    pcl::fromPCLPointCloud2(blob, l);
    labels->reserve(l.size());
    for (const pcl::Label& p : l)
        labels->push_back(p.label);
    return true;
}

} // namespace smx::pcd_provider
