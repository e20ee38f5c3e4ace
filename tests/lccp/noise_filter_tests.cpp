// The noise filter (appendix A.4) of LccpSegmenter against a reference written on std::map / std::set, rule for
// rule as PCL's mergeSmallSegments visited in supervoxel label order (the filter as it was in af01055, before
// it moved to arrays): on the same supervoxels and LCCP grouping, both implementations, P1 and P2, the same
// partition of the points, the same segment sizes in supervoxels and the same segment adjacency.
#include "lccp_support.h"

#include <smx/lccp/lccp_segmenter.h>
#include <smx/lccp/organized_supervoxels.h>
#include <smx/lccp/pcl_supervoxels.h>

#include <pcl/io/pcd_io.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

using smx::lccp::Implementation;
using smx::lccp::LccpParams;
using smx::lccp::LccpResult;
using Cloud = smx::test::LccpCloud;
using Clusters = std::map<uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr>;
using SegmentMap = std::map<uint32_t, std::set<uint32_t>>;

namespace {

SegmentMap referenceNeighbours(const std::map<uint32_t, uint32_t>& svToSeg,
                               const std::multimap<uint32_t, uint32_t>& svAdjacency)
{
    SegmentMap out;
    for (const auto& [a, b] : svAdjacency) {
        const auto ia = svToSeg.find(a), ib = svToSeg.find(b);
        if (ia == svToSeg.end() || ib == svToSeg.end() || ia->second == ib->second) continue;
        out[ia->second].insert(ib->second);
        out[ib->second].insert(ia->second);
    }
    return out;
}

// Appendix A.4, the reference: segments of <= n supervoxels merge into their largest neighbour.
void referenceMerge(unsigned n, std::map<uint32_t, uint32_t>& svToSeg, SegmentMap& segToSv,
                    const std::multimap<uint32_t, uint32_t>& svAdjacency, SegmentMap& neighbours)
{
    neighbours = referenceNeighbours(svToSeg, svAdjacency);
    if (n == 0) return;
    for (bool again = true; again;) {
        again = false;
        std::set<uint32_t> filtered;
        for (auto& [sv, seg] : svToSeg) {
            const uint32_t current = seg;
            const auto nb = neighbours.find(current);
            if (nb == neighbours.end() || nb->second.empty()) continue;
            if (segToSv[current].size() > n) continue;
            again = true;
            uint32_t largest = current;
            std::size_t largestSize = segToSv[current].size();
            for (uint32_t other : nb->second)
                if (segToSv[other].size() >= largestSize) largest = other, largestSize = segToSv[other].size();
            if (largest == current || filtered.count(largest) > 0) continue;
            seg = largest;
            filtered.insert(current);
            const std::set<uint32_t> moved = segToSv[current];
            segToSv[largest].insert(moved.begin(), moved.end());
        }
        for (uint32_t f : filtered)
            segToSv.erase(f);
        neighbours = referenceNeighbours(svToSeg, svAdjacency);
    }
}

struct Reference
{
    std::vector<uint32_t> labels; // per point: reference segment, 0 none
    SegmentMap segToSv, neighbours;
};

// PCL's LCCP (A.2-A.3) on the supervoxels with LccpSegmenter's settings, then the reference filter; the points
// labelled through their supervoxel (pointSv: label per point, 0 none).
Reference reference(const LccpParams& p, const Clusters& clusters, const std::multimap<uint32_t, uint32_t>& adjacency,
                    const std::vector<uint32_t>& pointSv)
{
    pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
    lccp.setConcavityToleranceThreshold(p.concavity_tolerance_deg);
    lccp.setSanityCheck(p.use_sanity_criterion);
    lccp.setSmoothnessCheck(p.use_smoothness_check, p.voxel_resolution, p.seed_resolution, p.smoothness_threshold);
    lccp.setKFactor(p.k_factor);
    lccp.setMinSegmentSize(0);
    lccp.setInputSupervoxels(clusters, adjacency);
    lccp.segment();
    std::map<uint32_t, uint32_t> grown, renumber, svToSeg;
    lccp.getSupervoxelToSegmentMap(grown);
    Reference r;
    for (const auto& [sv, seg] : grown) {
        const uint32_t label = renumber.emplace(seg, uint32_t(renumber.size() + 1)).first->second;
        svToSeg[sv] = label;
        r.segToSv[label].insert(sv);
    }
    referenceMerge(p.n_filter, svToSeg, r.segToSv, adjacency, r.neighbours);
    for (uint32_t sv : pointSv) {
        const auto it = svToSeg.find(sv);
        r.labels.push_back(it == svToSeg.end() ? 0 : it->second);
    }
    return r;
}

Reference pclReference(const Cloud& cloud, const LccpParams& p)
{
    Cloud::Ptr work(new Cloud(cloud));
    work->is_dense = false;
    pcl::SupervoxelClustering<pcl::PointXYZRGBA> super(p.voxel_resolution, p.seed_resolution);
    smx::lccp::configureSupervoxels(super, work, p);
    Clusters clusters;
    super.extract(clusters);
    super.refineSupervoxels(p.supervoxel_refinement, clusters);
    std::multimap<uint32_t, uint32_t> adjacency;
    super.getSupervoxelAdjacency(adjacency);
    std::vector<uint32_t> pointSv;
    for (const auto& q : *super.getLabeledCloud())
        pointSv.push_back(q.label);
    return reference(p, clusters, adjacency, pointSv);
}

Reference organizedReference(const Cloud& cloud, const LccpParams& p)
{
    const smx::lccp::SupervoxelSet sv = smx::lccp::organizedSupervoxels(cloud, p, p.threads);
    const smx::lccp::PclSupervoxels pclSv = smx::lccp::toPclSupervoxels(sv);
    std::vector<uint32_t> pointSv;
    for (std::size_t i = 0; i < sv.point_voxel.size(); ++i) {
        const int32_t o = smx::lccp::supervoxelOfPoint(sv, i);
        pointSv.push_back(o < 0 ? 0 : sv.labels[std::size_t(o)]);
    }
    return reference(p, pclSv.clusters, pclSv.adjacency, pointSv);
}

// The result's labels are a renumbering of the reference's; segment sizes in supervoxels and the adjacency agree.
void checkSame(const Reference& ref, const LccpResult& r)
{
    REQUIRE(r.labels.size() == ref.labels.size());
    std::map<uint32_t, uint32_t> toRef, fromRef;
    std::size_t conflicts = 0;
    for (std::size_t i = 0; i < r.labels.size(); ++i) {
        if ((r.labels[i] == 0) != (ref.labels[i] == 0)) ++conflicts;
        if (r.labels[i] == 0 || ref.labels[i] == 0) continue;
        const auto a = toRef.emplace(r.labels[i], ref.labels[i]).first;
        const auto b = fromRef.emplace(ref.labels[i], r.labels[i]).first;
        if (a->second != ref.labels[i] || b->second != r.labels[i]) ++conflicts;
    }
    CHECK(conflicts == 0);
    REQUIRE(toRef.size() == r.segments.size());
    std::size_t sizes = 0;
    for (const auto& s : r.segments) {
        const auto it = ref.segToSv.find(toRef[s.label]);
        sizes += s.supervoxels != (it == ref.segToSv.end() ? 0u : it->second.size());
    }
    CHECK(sizes == 0);
    std::set<std::pair<uint32_t, uint32_t>> edges;
    for (const auto& [a, ns] : ref.neighbours) {
        if (!fromRef.count(a)) continue;
        for (uint32_t b : ns)
            if (fromRef.count(b)) edges.insert(std::minmax(fromRef[a], fromRef[b]));
    }
    CHECK(std::vector<std::pair<uint32_t, uint32_t>>(edges.begin(), edges.end()) == r.adjacency);
}

} // namespace

TEST_CASE("noise filter (A.4): the same segments as the std::map reference on milk_cartoon, P1 and P2, both "
          "implementations")
{
    const Cloud cloud = smx::test::loadDataCloud("/pcl/milk_cartoon_all_small_clorox.pcd");
    for (const auto preset : {smx::lccp::Preset::P1, smx::lccp::Preset::P2})
        for (const auto impl : {Implementation::Pcl, Implementation::Organized}) {
            LccpParams p = LccpParams::preset(preset);
            p.implementation = impl;
            const LccpResult r = smx::lccp::LccpSegmenter(p).segment(cloud);
            const Reference ref = impl == Implementation::Pcl ? pclReference(cloud, p) : organizedReference(cloud, p);
            INFO((preset == smx::lccp::Preset::P1 ? "P1, " : "P2, ")
                 << smx::lccp::implementationName(impl) << ": " << r.segments.size() << " segments");
            CHECK(r.segments.size() > 100); // many small segments: the filter has work
            checkSame(ref, r);
        }
}
