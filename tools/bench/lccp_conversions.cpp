#include "lccp_conversions.h"

#include "bench_process.h"

#include <smx/perception/pcl.h>

namespace smx::bench {

ConversionTimes timeConversions(const simulator::RenderedCloud& frame, const std::vector<uint32_t>& labels, int samples)
{
    msg::PointCloud in;
    in.width(frame.width);
    in.height(frame.height);
    in.xyz() = frame.xyz;
    in.rgb() = frame.rgb;
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    msg::LabeledPointCloud out;
    ConversionTimes t;
    for (int i = 0; i < samples + 1; ++i) { // the first one allocates: not counted
        auto t0 = Clock::now();
        perception::toPcl(in, cloud);
        const double a = millis(Clock::now() - t0);
        t0 = Clock::now();
        perception::fromPcl(cloud, labels, out);
        const double b = millis(Clock::now() - t0);
        if (i == 0) continue;
        t.toPclMs.push_back(a);
        t.fromPclMs.push_back(b);
    }
    return t;
}

} // namespace smx::bench
