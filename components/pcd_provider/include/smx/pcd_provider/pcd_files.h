// PCD files for the PcdProvider: resolving a file / folder / glob to a sorted list, and loading one
// file (XYZ, XYZRGB or XYZRGBA, organized or not) into an XYZRGBA cloud. No DDS.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace smx::pcd_provider {

// `pattern` is a .pcd file, a folder (its *.pcd files) or a glob; the result is sorted by path.
// Throws std::runtime_error naming `pattern` when nothing matches.
std::vector<std::string> listPcdFiles(const std::string& pattern);

// Loads `path` into `out` (layout kept; XYZ-only files get grey 128, alpha 255) and, when `labels`
// is given, the file's `label` field in point order (a labeled data set's ground truth, as mOSD's),
// or nothing when it has none. Returns whether it had one.
// Throws std::runtime_error naming the file when it is missing, unreadable, malformed or has no x, y, z.
bool loadPcd(const std::string& path, pcl::PointCloud<pcl::PointXYZRGBA>& out,
             std::vector<uint32_t>* labels = nullptr);

} // namespace smx::pcd_provider
