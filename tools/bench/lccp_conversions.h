// Part of the LCCP benchmark's overhead split: the message <-> PCL conversions the LccpSegmenter
// component makes for every cloud (smx_perception), timed in-process without DDS.
#pragma once

#include <smx/simulator/renderer.h>

#include <cstdint>
#include <vector>

namespace smx::bench {

struct ConversionTimes
{
    std::vector<double> toPclMs;   // msg::PointCloud -> pcl::PointCloud<PointXYZRGBA>
    std::vector<double> fromPclMs; // pcl cloud + labels -> msg::LabeledPointCloud
};

// `samples` times each, into the same (reused) output objects, as the component does.
ConversionTimes timeConversions(const simulator::RenderedCloud& frame, const std::vector<uint32_t>& labels,
                                int samples);

} // namespace smx::bench
