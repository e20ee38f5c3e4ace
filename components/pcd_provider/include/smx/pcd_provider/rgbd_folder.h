// TUM-RGB-D-style folders for the PcdProvider (issue 27): colour/depth PNG pairs listed and associated
// in time, and one pair back-projected into an organized cloud. Plain data: no DDS, PCL or OpenCV types
// (the cloud and the intrinsics are the perception layer's, smx/perception/rgbd_cloud.h).
//
// A folder is read in one of two layouts (TUM RGB-D benchmark, Sturm et al. 2012, "File Formats"):
//   - rgb.txt and depth.txt: lines `timestamp filename` (filename relative to the folder), `#` comments;
//     rgb/*.png 8-bit colour, depth/*.png 16-bit depth (metres = value / depth_scale, 0 = no depth).
//     Frames are associated as TUM's associate.py does: the pairs with |t_depth - t_rgb| < max_difference,
//     closest first, each frame used once; the result in depth time order.
//   - no rgb.txt or depth.txt, but rgb/ and depth/ subfolders: PNGs pair by equal file name (sorted by it).
// An optional camera.txt in the folder overrides the intrinsics (see readRgbdIntrinsics).
#pragma once

#include <smx/perception/rgbd_cloud.h>

#include <cstdint>
#include <string>
#include <vector>

namespace smx::pcd_provider {

// Pinhole intrinsics of the depth camera and the depth PNG's scale. Defaults: TUM RGB-D's "ROS default"
// calibration (File Formats page, "Intrinsic Camera Calibration of the Kinect") and its factor 5000
// (a 16-bit value of 5000 is 1 m).
// fx, fy, cx, cy: the perception layer's Intrinsics (px), whose defaults these are.
struct RgbdIntrinsics : perception::Intrinsics
{
    double depth_scale = 5000.0;   // depth PNG units per metre
};

// One associated colour/depth pair. name: the depth file's stem; stamp: the depth timestamp (s) from
// depth.txt, or the pair's index (0, 1, ...) in the subfolder layout. Paths include the folder.
struct RgbdFrame
{
    std::string name;
    double stamp = 0;
    std::string rgb_path, depth_path;
};

// The perception layer's cloud: organized, point i is pixel (i % width, i / width); metres, camera frame
// (x right, y down, z forward); NaN xyz: no depth.
using RgbdCloud = perception::RgbdCloud;

// Whether `path` is a folder with rgb.txt or depth.txt, or with rgb/ and depth/ subfolders.
bool isRgbdFolder(const std::string& path);

// The folder's associated frames (layouts above). Throws std::runtime_error naming the folder or the
// file and line: no such folder, neither layout, only one of rgb.txt / depth.txt, a malformed line
// (`depth.txt:4: ...`), a listed file that does not exist, no pair at all, max_difference <= 0.
// kRgbdMaxDifference: associate.py's default --max_difference (s).
inline constexpr double kRgbdMaxDifference = 0.02;
std::vector<RgbdFrame> listRgbdFolder(const std::string& folder, double max_difference = kRgbdMaxDifference);

// The defaults above, overridden by `folder`/camera.txt when it exists: lines `key value` with keys
// fx, fy, cx, cy, depth_scale (any subset), `#` comments. Throws naming camera.txt:line for an unknown
// key, a value that is not a number, or fx, fy or depth_scale <= 0.
RgbdIntrinsics readRgbdIntrinsics(const std::string& folder);

// Reads the pair into `out` (width x height of the images). Throws std::runtime_error naming the file:
// missing or unreadable, colour not 8-bit (grey, BGR or BGRA), depth not 16-bit single-channel, sizes
// differ; or intrinsics with fx, fy or depth_scale <= 0.
void loadRgbdFrame(const RgbdFrame& frame, const RgbdIntrinsics& intrinsics, RgbdCloud& out);

} // namespace smx::pcd_provider
