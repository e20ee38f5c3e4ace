// LCCP segmentation over PCL's SupervoxelClustering + LCCPSegmentation (see lccp_segmenter.h).
#include <smx/lccp/lccp_segmenter.h>
#include <smx/lccp/organized_supervoxels.h>
#include <smx/lccp/pcl_supervoxels.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/common/point_tests.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <thread>

namespace smx::lccp {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

void invalidate(pcl::PointXYZRGBA& p)
{
    p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
}

void addWarning(LccpResult& r, const std::string& w)
{
    r.warning += (r.warning.empty() ? "" : "; ") + w;
}

std::size_t countFinite(const Cloud& c)
{
    return static_cast<std::size_t>(
        std::count_if(c.begin(), c.end(), [](const pcl::PointXYZRGBA& p) { return pcl::isFinite(p); }));
}

// Section III.C: ground plane subtraction, PCL's RANSAC plane fit on every finite point (the reference,
// ground_sample_points = 0). False when no plane is found; the plane as a, b, c, d otherwise.
bool fitPlaneFull(const Cloud& work, const pcl::PointIndices::Ptr& finite, const LccpParams& params,
                  std::array<float, 4>& plane)
{
    pcl::SACSegmentation<pcl::PointXYZRGBA> sac;
    sac.setOptimizeCoefficients(true);
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(params.ground_distance);
    sac.setMaxIterations(params.ground_ransac_iterations);
    Cloud::ConstPtr in(&work, [](const Cloud*) {}); // non-owning: `work` outlives `sac`
    sac.setInputCloud(in);
    sac.setIndices(finite);
    pcl::PointIndices inliers;
    pcl::ModelCoefficients coeff;
    sac.segment(inliers, coeff);
    if (inliers.indices.empty() || coeff.values.size() != 4) return false;
    plane = {coeff.values[0], coeff.values[1], coeff.values[2], coeff.values[3]};
    return true;
}

// Section III.C: ground plane subtraction, RANSAC (Fischler & Bolles 1981) with the hypotheses scored on a
// sample, then the least-squares plane of all finite points within ground_distance of the best one (what
// PCL's optimizeModelCoefficients computes: the smallest eigenvector of their covariance, through their mean).
bool fitPlaneSampled(const Cloud& work, const std::vector<int>& finite, const LccpParams& params,
                     std::array<float, 4>& plane)
{
    const std::size_t stride = std::max<std::size_t>(1, finite.size() / std::max(1u, params.ground_sample_points));
    std::vector<float> x, y, z;
    for (std::size_t k = 0; k < finite.size(); k += stride) {
        const auto& p = work[std::size_t(finite[k])];
        x.push_back(p.x), y.push_back(p.y), z.push_back(p.z);
    }
    const std::size_t n = x.size();
    const float t = params.ground_distance;
    std::mt19937 rng(12345); // fixed: the same cloud gives the same plane
    std::uniform_int_distribution<std::size_t> pick(0, n - 1);
    std::size_t best = 0;
    std::array<float, 4> h{};
    for (int it = 0; it < params.ground_ransac_iterations; ++it) {
        const std::size_t i = pick(rng), j = pick(rng), k = pick(rng);
        const Eigen::Vector3f a(x[i], y[i], z[i]), b(x[j], y[j], z[j]), c(x[k], y[k], z[k]);
        Eigen::Vector3f nrm = (b - a).cross(c - a);
        const float len = nrm.norm();
        if (!(len > 1e-12f)) continue; // two points the same, or collinear
        nrm /= len;
        float d = -nrm.dot(a);
        if (d < 0) nrm = -nrm, d = -d; // towards the camera at the origin
        std::size_t in = 0, behind = 0, front = 0;
        for (std::size_t q = 0; q < n; ++q) {
            const float s = nrm[0] * x[q] + nrm[1] * y[q] + nrm[2] * z[q] + d;
            in += std::abs(s) < t;
            behind += s <= -t;
            front += s >= t;
        }
        // Ground carries the scene on its camera side: a plane with more behind it than in front is not it
        // (five_people.pcd: without this a plane through the nearest people's backs, 88 % of a sample behind it).
        if (behind > front) continue;
        if (in > best) best = in, h = {nrm[0], nrm[1], nrm[2], d};
    }
    if (best < 3) return false;
    Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    std::size_t count = 0;
    for (int i : finite) {
        const auto& p = work[std::size_t(i)];
        if (std::abs(h[0] * p.x + h[1] * p.y + h[2] * p.z + h[3]) >= t) continue;
        const Eigen::Vector3d v(p.x, p.y, p.z);
        mean += v, sum += v * v.transpose(), ++count;
    }
    if (count < 3) return false;
    mean /= double(count);
    const Eigen::Matrix3d cov = sum / double(count) - mean * mean.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    const Eigen::Vector3d nrm = eig.eigenvectors().col(0); // eigenvalues ascending
    plane = {float(nrm[0]), float(nrm[1]), float(nrm[2]), float(-nrm.dot(mean))};
    return true;
}

// Section III.C: ground plane subtraction on the finite points of `work`.
GroundPlane findGround(const Cloud& work, const LccpParams& params)
{
    GroundPlane g;
    g.removed.assign(work.size(), 0);
    const auto t0 = Clock::now();
    pcl::PointIndices::Ptr finite(new pcl::PointIndices);
    for (std::size_t i = 0; i < work.size(); ++i)
        if (pcl::isFinite(work[i])) finite->indices.push_back(static_cast<int>(i));
    if (finite->indices.size() < 3) return g;
    std::array<float, 4> plane{};
    const bool found = params.ground_sample_points == 0 ? fitPlaneFull(work, finite, params, plane)
                                                        : fitPlaneSampled(work, finite->indices, params, plane);
    if (!found) {
        g.warning = "no ground plane found; segmenting the whole cloud";
        g.seconds = since(t0);
        return g;
    }
    auto [a, b, c, d] = plane;
    if (d < 0) { // orient the normal towards the camera at the origin
        a = -a, b = -b, c = -c, d = -d;
    }
    g.plane = {a, b, c, d};
    g.found = true;
    // Keep only points on the camera side, farther than ground_distance from the plane.
    for (int i : finite->indices) {
        const pcl::PointXYZRGBA& p = work[static_cast<std::size_t>(i)];
        if (a * p.x + b * p.y + c * p.z + d < params.ground_distance) {
            g.removed[std::size_t(i)] = 1;
            ++g.points;
        }
    }
    g.seconds = since(t0);
    return g;
}

// Points segment() does not consider become NaN: with the camera transform those at z <= 0 (it takes
// log z), and those beyond max_depth.
void dropUnusable(Cloud& work, const LccpParams& p)
{
    for (auto& pt : work) {
        if (p.use_single_camera_transform && !(pt.z > 0)) invalidate(pt);
        if (p.max_depth > 0 && pt.z > p.max_depth) invalidate(pt);
    }
}

// Per-segment point counts, centroids and boxes from the per-point labels; relabels to 1..N.
void collectSegments(const Cloud& cloud, std::vector<uint32_t>& labels,
                     const std::map<uint32_t, std::set<uint32_t>>& segToSv,
                     const std::map<uint32_t, std::set<uint32_t>>& adjacency, LccpResult& r)
{
    struct Acc
    {
        uint32_t n = 0;
        std::size_t first = 0; // its first point, row-major
        double sx = 0, sy = 0, sz = 0;
        std::array<float, 3> lo{}, hi{};
    };
    uint32_t maxRaw = 0;
    for (uint32_t l : labels)
        maxRaw = std::max(maxRaw, l);
    std::vector<Acc> acc(std::size_t(maxRaw) + 1); // by raw (supervoxel) label
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] == 0) continue;
        const auto& p = cloud[i];
        Acc& a = acc[labels[i]];
        if (a.n == 0) a.lo = a.hi = {p.x, p.y, p.z}, a.first = i;
        ++a.n;
        a.sx += p.x, a.sy += p.y, a.sz += p.z;
        const std::array<float, 3> v{p.x, p.y, p.z};
        for (int k = 0; k < 3; ++k)
            a.lo[k] = std::min(a.lo[k], v[k]), a.hi[k] = std::max(a.hi[k], v[k]);
    }
    // Numbered 1..N in the order of their first point: PCL's supervoxel (hence segment) labels
    // follow the order of memory addresses, so one cloud segmented twice got permuted labels.
    std::vector<std::pair<std::size_t, uint32_t>> order;
    for (uint32_t raw = 1; raw <= maxRaw; ++raw)
        if (acc[raw].n > 0) order.emplace_back(acc[raw].first, raw);
    std::sort(order.begin(), order.end());
    std::vector<uint32_t> newLabel(std::size_t(maxRaw) + 1, 0);
    for (const auto& [first, raw] : order) {
        const Acc& a = acc[raw];
        Segment s;
        s.label = static_cast<uint32_t>(r.segments.size() + 1);
        s.points = a.n;
        auto sv = segToSv.find(raw);
        s.supervoxels = sv == segToSv.end() ? 0 : static_cast<uint32_t>(sv->second.size());
        s.centroid = {float(a.sx / a.n), float(a.sy / a.n), float(a.sz / a.n)};
        s.bbox_min = a.lo;
        s.bbox_max = a.hi;
        newLabel[raw] = s.label;
        r.segments.push_back(s);
    }
    for (uint32_t& l : labels)
        if (l != 0) l = newLabel[l];
    std::set<std::pair<uint32_t, uint32_t>> edges;
    auto relabel = [&](uint32_t raw) { return raw <= maxRaw ? newLabel[raw] : 0u; };
    for (const auto& [a, ns] : adjacency) {
        const uint32_t la = relabel(a);
        if (la == 0) continue;
        for (uint32_t b : ns) {
            const uint32_t lb = relabel(b);
            if (lb == 0 || lb == la) continue;
            edges.insert(std::minmax(la, lb));
        }
    }
    r.adjacency.assign(edges.begin(), edges.end());
}

// Appendix A.2-A.3: convexity graph (eq. 1-5) and region growing (PCL's LCCP); its noise filter is off here.
pcl::LCCPSegmentation<pcl::PointXYZRGBA> makeLccp(const LccpParams& p)
{
    pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
    lccp.setConcavityToleranceThreshold(p.concavity_tolerance_deg);
    lccp.setSanityCheck(p.use_sanity_criterion);
    lccp.setSmoothnessCheck(p.use_smoothness_check, p.voxel_resolution, p.seed_resolution, p.smoothness_threshold);
    lccp.setKFactor(p.k_factor);
    lccp.setMinSegmentSize(0); // appendix A.4 in mergeSmallSegments below
    return lccp;
}

using SegmentMap = std::map<uint32_t, std::set<uint32_t>>; // segment -> supervoxels, or -> neighbour segments

// Appendix A.4's data on arrays: supervoxels by position in label order, segments by label (1..S).
class SegmentMerger
{
  public:
    SegmentMerger(const std::map<uint32_t, uint32_t>& svToSeg, const std::multimap<uint32_t, uint32_t>& svAdjacency)
    {
        uint32_t maxSv = 0, maxSeg = 0;
        for (const auto& [sv, seg] : svToSeg)
            maxSv = std::max(maxSv, sv), maxSeg = std::max(maxSeg, seg);
        std::vector<int32_t> position(std::size_t(maxSv) + 1, -1);
        for (const auto& [sv, seg] : svToSeg) {
            position[sv] = int32_t(sv_.size());
            sv_.push_back(sv), seg_.push_back(seg);
        }
        members_.resize(std::size_t(maxSeg) + 1);
        for (std::size_t i = 0; i < sv_.size(); ++i)
            members_[seg_[i]].push_back(sv_[i]); // in label order: sorted
        for (const auto& [a, b] : svAdjacency) {
            const int32_t ia = a <= maxSv ? position[a] : -1, ib = b <= maxSv ? position[b] : -1;
            if (ia >= 0 && ib >= 0) pairs_.emplace_back(uint32_t(ia), uint32_t(ib));
        }
        neighbours();
    }

    // PCL's mergeSmallSegments, rule for rule (see mergeSmallSegments below), on the arrays.
    void merge(unsigned n)
    {
        std::vector<char> filtered(members_.size(), 0);
        std::vector<uint32_t> filteredList, joined;
        for (bool again = true; again;) {
            again = false;
            for (uint32_t& seg : seg_) { // supervoxels in label order
                const uint32_t current = seg;
                if (start_[current] == start_[current + 1]) continue; // no neighbour segment
                if (members_[current].size() > n) continue;
                again = true;
                uint32_t largest = current;
                std::size_t largestSize = members_[current].size();
                for (uint32_t k = start_[current]; k < start_[current + 1]; ++k) { // neighbours ascending
                    const uint32_t other = list_[k];
                    if (members_[other].size() >= largestSize) largest = other, largestSize = members_[other].size();
                }
                if (largest == current || filtered[largest]) continue;
                seg = largest;
                if (!filtered[current]) filtered[current] = 1, filteredList.push_back(current);
                joined.clear();
                std::set_union(members_[largest].begin(), members_[largest].end(), members_[current].begin(),
                               members_[current].end(), std::back_inserter(joined));
                members_[largest].swap(joined);
            }
            for (uint32_t f : filteredList)
                members_[f].clear(), filtered[f] = 0;
            filteredList.clear();
            neighbours();
        }
    }

    void output(std::map<uint32_t, uint32_t>& svToSeg, SegmentMap& segToSv, SegmentMap& segNeighbours) const
    {
        svToSeg.clear(), segToSv.clear(), segNeighbours.clear();
        for (std::size_t i = 0; i < sv_.size(); ++i)
            svToSeg.emplace_hint(svToSeg.end(), sv_[i], seg_[i]);
        for (std::size_t s = 0; s < members_.size(); ++s) {
            if (!members_[s].empty())
                segToSv.emplace_hint(segToSv.end(), uint32_t(s),
                                     std::set<uint32_t>(members_[s].begin(), members_[s].end()));
            if (start_[s] < start_[s + 1])
                segNeighbours.emplace_hint(
                    segNeighbours.end(), uint32_t(s),
                    std::set<uint32_t>(list_.begin() + start_[s], list_.begin() + start_[s + 1]));
        }
    }

  private:
    // Segments that share a supervoxel adjacency (PCL's computeSegmentAdjacency): per segment its neighbour
    // segments, ascending and each once, in list_[start_[s]] .. list_[start_[s + 1] - 1].
    void neighbours()
    {
        const std::size_t segs = members_.size();
        start_.assign(segs + 1, 0);
        for (const auto& [i, j] : pairs_)
            if (seg_[i] != seg_[j]) ++start_[seg_[i] + 1], ++start_[seg_[j] + 1];
        for (std::size_t s = 0; s < segs; ++s)
            start_[s + 1] += start_[s];
        list_.resize(start_[segs]);
        std::vector<uint32_t> fill(start_.begin(), start_.end() - 1);
        for (const auto& [i, j] : pairs_) {
            const uint32_t a = seg_[i], b = seg_[j];
            if (a != b) list_[fill[a]++] = b, list_[fill[b]++] = a;
        }
        uint32_t out = 0; // sort and deduplicate each segment's list in place
        for (std::size_t s = 0; s < segs; ++s) {
            const auto b = list_.begin() + start_[s], e = list_.begin() + start_[s + 1];
            std::sort(b, e);
            const uint32_t begin = out;
            for (auto it = b; it != e; ++it)
                if (it == b || *it != *(it - 1)) list_[out++] = *it;
            start_[s] = begin;
        }
        start_[segs] = out;
        list_.resize(out);
    }

    std::vector<uint32_t> sv_, seg_;                   // per supervoxel in label order: label, segment
    std::vector<std::vector<uint32_t>> members_;       // per segment: its supervoxels (PCL's set), sorted
    std::vector<std::pair<uint32_t, uint32_t>> pairs_; // the supervoxel adjacency, as positions
    std::vector<uint32_t> start_, list_;               // neighbour segments (neighbours())
};

// Appendix A.4: segments of <= n_filter supervoxels merge into their largest neighbour. PCL's
// mergeSmallSegments, rule for rule, but visiting the supervoxels in label order: PCL visits the vertices of
// its boost::adjacency_list<setS, setS> in the order of their addresses, so its labels changed with the heap
// (the organized implementation's labels of one room frame differed on up to 16366 points between runs).
// Its rules, kept: a pass visits every supervoxel (a small segment's supervoxels each choose the largest
// neighbour then, by the segment sizes of that moment), the neighbours are those of the pass's start, a
// supervoxel stays if its choice has been merged away in the pass, the merged segments' supervoxel sets are
// dropped at the pass's end; neighbour ties go to the higher label. Arrays instead of std::map / std::set
// (the same sets, in the same order): on the mOSD scenes the filter took 3.5 ms of a scene's 11 ms LCCP stage.
void mergeSmallSegments(unsigned n, std::map<uint32_t, uint32_t>& svToSeg, SegmentMap& segToSv,
                        const std::multimap<uint32_t, uint32_t>& svAdjacency, SegmentMap& neighbours)
{
    SegmentMerger merger(svToSeg, svAdjacency);
    if (n > 0) merger.merge(n);
    merger.output(svToSeg, segToSv, neighbours);
}

// Appendix A.2-A.4 on the supervoxels: PCL's convexity graph and region growing, then the noise filter.
// Segments are numbered as PCL numbers them when it visits the supervoxels in label order.
void groupSupervoxels(const LccpParams& p, const std::map<uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr>& clusters,
                      const std::multimap<uint32_t, uint32_t>& svAdjacency, std::map<uint32_t, uint32_t>& svToSeg,
                      SegmentMap& segToSv, SegmentMap& segAdjacency)
{
    pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp = makeLccp(p);
    lccp.setInputSupervoxels(clusters, svAdjacency);
    lccp.segment();
    std::map<uint32_t, uint32_t> grown;
    lccp.getSupervoxelToSegmentMap(grown);
    std::map<uint32_t, uint32_t> renumber;
    svToSeg.clear(), segToSv.clear();
    for (const auto& [sv, seg] : grown) {
        const uint32_t label = renumber.emplace(seg, uint32_t(renumber.size() + 1)).first->second;
        svToSeg[sv] = label;
        segToSv[label].insert(sv);
    }
    mergeSmallSegments(p.n_filter, svToSeg, segToSv, svAdjacency, segAdjacency);
}

// The organized implementation's appendix A.1 (organized_supervoxels.h), then PCL's LCCP on its supervoxels.
void segmentOrganized(const Cloud& work, const LccpParams& p, LccpResult& r)
{
    auto t0 = Clock::now();
    const SupervoxelSet sv = organizedSupervoxels(work, p, p.threads);
    r.seconds_supervoxels = since(t0);
    r.supervoxels = sv.labels.size();
    if (sv.labels.empty()) {
        addWarning(r, sv.warning.empty() ? "no supervoxels: nothing segmented" : sv.warning + ": nothing segmented");
        return;
    }
    t0 = Clock::now();
    PclSupervoxels pclSv = toPclSupervoxels(sv);
    std::map<uint32_t, uint32_t> svToSeg;
    SegmentMap segToSv, segAdjacency;
    groupSupervoxels(p, pclSv.clusters, pclSv.adjacency, svToSeg, segToSv, segAdjacency);
    std::vector<uint32_t> segOf(sv.labels.size(), 0);
    for (std::size_t i = 0; i < sv.labels.size(); ++i) {
        auto it = svToSeg.find(sv.labels[i]);
        segOf[i] = it == svToSeg.end() ? 0 : it->second;
    }
    // Per pixel: its voxel's supervoxel's segment (two halves of the rows in parallel).
    auto label = [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const int32_t o = supervoxelOfPoint(sv, i);
            r.labels[i] = o < 0 ? 0 : segOf[std::size_t(o)];
        }
    };
    const std::size_t n = r.labels.size();
    if (p.threads > 1 && n >= 65536) {
        std::thread half(label, n / 2, n);
        label(0, n / 2);
        half.join();
    } else {
        label(0, n);
    }
    collectSegments(work, r.labels, segToSv, segAdjacency, r);
    r.seconds_lccp = since(t0);
}

// PCL's appendix A.1 (SupervoxelClustering), then its LCCP (A.2-A.4) on those supervoxels.
void segmentPcl(const Cloud::Ptr& work, const LccpParams& p, LccpResult& r)
{
    // Appendix A.1: linear patch graph from supervoxels [15].
    auto t0 = Clock::now();
    pcl::SupervoxelClustering<pcl::PointXYZRGBA> super(p.voxel_resolution, p.seed_resolution);
    configureSupervoxels(super, work, p);
    std::map<uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> clusters;
    super.extract(clusters);
    if (p.supervoxel_refinement > 0 && !clusters.empty()) super.refineSupervoxels(p.supervoxel_refinement, clusters);
    r.seconds_supervoxels = since(t0);
    r.supervoxels = clusters.size();
    if (clusters.empty()) {
        addWarning(r, "no supervoxels: nothing segmented");
        return;
    }
    std::multimap<uint32_t, uint32_t> svAdjacency;
    super.getSupervoxelAdjacency(svAdjacency);

    // Appendix A.2-A.4: convexity graph (eq. 1-5), region growing, noise filter n_filter.
    t0 = Clock::now();
    std::map<uint32_t, uint32_t> svToSeg;
    SegmentMap segToSv, segAdjacency;
    groupSupervoxels(p, clusters, svAdjacency, svToSeg, segToSv, segAdjacency);
    pcl::PointCloud<pcl::PointXYZL>::Ptr labeled = super.getLabeledCloud(); // safe: input not empty
    for (std::size_t i = 0; i < labeled->size() && i < r.labels.size(); ++i) {
        const auto it = svToSeg.find((*labeled)[i].label); // supervoxel label; 0 (none) is in no segment
        r.labels[i] = it == svToSeg.end() ? 0 : it->second;
    }
    collectSegments(*work, r.labels, segToSv, segAdjacency, r);
    r.seconds_lccp = since(t0);
}

// Most supervoxels left as segments of their own: nothing connected them (appendix A.1's adjacency needs
// voxels that touch; far points of a Kinect are farther apart than a 0.5 cm voxel).
void warnIfSingletons(const LccpParams& p, LccpResult& r)
{
    if (r.supervoxels == 0) return;
    const auto single = std::size_t(
        std::count_if(r.segments.begin(), r.segments.end(), [](const Segment& s) { return s.supervoxels == 1; }));
    const double fraction = double(single) / double(r.supervoxels);
    if (!(fraction > p.singleton_warning_fraction)) return;
    char pct[16];
    std::snprintf(pct, sizeof pct, "%.0f", 100 * fraction);
    addWarning(r, std::to_string(single) + " of " + std::to_string(r.supervoxels) + " supervoxels (" + pct +
                      " %) are segments of their own: the voxels are too small for the point spacing (far or "
                      "sparse points); set use_single_camera_transform: true, a max_depth, or a larger "
                      "voxel_resolution");
}

} // namespace

const char* implementationName(Implementation i)
{
    return i == Implementation::Organized ? "organized" : "pcl";
}

Implementation parseImplementation(const std::string& name)
{
    if (name == "pcl") return Implementation::Pcl;
    if (name == "organized") return Implementation::Organized;
    throw std::invalid_argument("LCCP implementation '" + name + "' is not one of: pcl, organized");
}

LccpParams LccpParams::preset(Preset p)
{
    LccpParams params;
    if (p == Preset::P2) { // Appendix, Tab. II, P2: v = 0.75 cm, s = 6 cm, n_filter = 1
        params.voxel_resolution = 0.0075f;
        params.seed_resolution = 0.06f;
        params.n_filter = 1;
    }
    return params;
}

LccpParams LccpParams::roomScale()
{
    LccpParams params = preset(Preset::P2);
    params.voxel_resolution = 0.015f;  // log-z voxel depth that joins the Kinect's depth layers (2.9e-3 z) up to 5 m
    params.use_single_camera_transform = true;
    params.max_depth = 5.0f;
    params.remove_ground_plane = true;
    return params;
}

float medianDepth(const pcl::PointCloud<pcl::PointXYZRGBA>& cloud, size_t stride)
{
    std::vector<float> z;
    z.reserve(cloud.size() / std::max<size_t>(1, stride) + 1);
    for (size_t i = 0; i < cloud.size(); i += std::max<size_t>(1, stride))
        if (std::isfinite(cloud[i].z) && cloud[i].z > 0) z.push_back(cloud[i].z);
    if (z.empty()) return 0;
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    return z[z.size() / 2];
}

LccpResult LccpSegmenter::segment(const Cloud& cloud) const
{
    LccpResult r;
    r.labels.assign(cloud.size(), 0);
    const LccpParams& p = params_;
    if (cloud.empty()) {
        r.warning = "empty cloud: nothing to segment";
        return r;
    }
    if (!(p.voxel_resolution > 0) || !(p.seed_resolution > 0)) {
        r.warning = "voxel and seed resolution must be positive: nothing segmented";
        return r;
    }
    Cloud::Ptr work(new Cloud(cloud));
    work->is_dense = false;
    dropUnusable(*work, p);
    std::size_t finite = countFinite(*work);
    if (finite < p.min_points) {
        r.warning = "cloud has " + std::to_string(finite) + " finite points (fewer than " +
                    std::to_string(p.min_points) + (p.max_depth > 0 ? " within max_depth" : "") +
                    "): nothing segmented";
        return r;
    }
    if (p.remove_ground_plane) {
        const GroundPlane g = findGround(*work, p);
        r.seconds_ground = g.seconds;
        if (!g.warning.empty()) addWarning(r, g.warning);
        r.ground_found = g.found;
        r.ground_plane = g.plane;
        r.ground_points = g.points;
        for (std::size_t i = 0; i < work->size(); ++i)
            if (g.removed[i]) invalidate((*work)[i]);
        finite -= r.ground_points;
        if (finite < p.min_points) {
            r.warning = "only " + std::to_string(finite) + " points off the ground plane: nothing segmented";
            return r;
        }
    }
    if (p.implementation == Implementation::Organized)
        segmentOrganized(*work, p, r);
    else
        segmentPcl(work, p, r);
    warnIfSingletons(p, r);
    return r;
}

GroundPlane LccpSegmenter::groundPlane(const Cloud& cloud) const
{
    Cloud work(cloud);
    dropUnusable(work, params_);
    return findGround(work, params_);
}

} // namespace smx::lccp
