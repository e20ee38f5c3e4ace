// A rendered cloud as a PCL cloud, for code that feeds the simulator to PCL directly (smx eval, the
// LCCP tests, the perception benchmark). Header-only, so that smx_simulator itself needs no PCL.
#pragma once

#include <smx/simulator/renderer.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace smx::simulator {

// Organized like the render; NaN where nothing was seen; frame "camera".
inline pcl::PointCloud<pcl::PointXYZRGBA> toPcl(const RenderedCloud& c)
{
    pcl::PointCloud<pcl::PointXYZRGBA> out;
    out.resize(size_t(c.width) * c.height);
    out.width = c.width;
    out.height = c.height;
    out.is_dense = false;
    out.header.frame_id = "camera";
    for (size_t i = 0; i < out.size(); ++i) {
        auto& p = out[i];
        p.x = c.xyz[3 * i], p.y = c.xyz[3 * i + 1], p.z = c.xyz[3 * i + 2];
        p.r = c.rgb[3 * i], p.g = c.rgb[3 * i + 1], p.b = c.rgb[3 * i + 2], p.a = 255;
    }
    return out;
}

} // namespace smx::simulator
