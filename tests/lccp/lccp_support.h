// What the lccp tests share: the repository's data clouds, the check that labels and segments agree,
// the count of large segments.
#pragma once

#include <smx/lccp/lccp_segmenter.h>

#include <pcl/common/point_tests.h>
#include <pcl/io/pcd_io.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstddef>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace smx::test {

using LccpCloud = pcl::PointCloud<pcl::PointXYZRGBA>;

// A file of the repository's data/, `relative` as "/pcl/milk_cartoon_all_small_clorox.pcd".
inline std::string dataFile(const std::string& relative)
{
    return std::string(SMX_DATA_DIR) + relative;
}

inline LccpCloud loadCloud(const std::string& path)
{
    LccpCloud cloud;
    REQUIRE(pcl::io::loadPCDFile(path, cloud) == 0);
    return cloud;
}

// A cloud of data/; a missing file fails the test, naming it.
inline LccpCloud loadDataCloud(const std::string& relative)
{
    const std::string path = dataFile(relative);
    if (!std::filesystem::exists(path)) {
        FAIL("missing test data: " << path << " not found (data/pcl/ of the repository)");
    }
    return loadCloud(path);
}

// One label per point, within the segments; points without depth unlabeled; segment k labelled k + 1 with
// as many points as carry its label; adjacency pairs (a < b) of existing segments.
inline void checkConsistent(const LccpCloud& in, const lccp::LccpResult& r)
{
    REQUIRE(r.labels.size() == in.size());
    std::vector<uint32_t> counts(r.segments.size() + 1, 0);
    for (std::size_t i = 0; i < in.size(); ++i) {
        REQUIRE(r.labels[i] <= r.segments.size());
        if (!pcl::isFinite(in[i])) CHECK(r.labels[i] == 0);
        ++counts[r.labels[i]];
    }
    for (std::size_t k = 0; k < r.segments.size(); ++k) {
        CHECK(r.segments[k].label == k + 1);
        CHECK(r.segments[k].points == counts[k + 1]);
    }
    for (const auto& [a, b] : r.adjacency) {
        CHECK(a < b);
        CHECK(a >= 1);
        CHECK(b <= r.segments.size());
    }
}

// The finite points of `organized` in a shuffled order, as one row: an unorganized cloud of the same scene.
inline LccpCloud unorganized(const LccpCloud& organized)
{
    LccpCloud cloud;
    for (const auto& p : organized)
        if (pcl::isFinite(p)) cloud.push_back(p);
    std::shuffle(cloud.begin(), cloud.end(), std::mt19937(3));
    cloud.width = static_cast<uint32_t>(cloud.size());
    cloud.height = 1;
    return cloud;
}

inline std::size_t bigSegments(const lccp::LccpResult& r, uint32_t minPoints)
{
    return static_cast<std::size_t>(std::count_if(r.segments.begin(), r.segments.end(),
                                                  [&](const lccp::Segment& s) { return s.points >= minPoints; }));
}

} // namespace smx::test
