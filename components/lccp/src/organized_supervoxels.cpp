// VCCS supervoxels on a per-pixel voxel hash (see organized_supervoxels.h). Written against the behaviour of
// PCL 1.13's SupervoxelClustering / OctreePointCloudAdjacency (not their code): the same voxel keys, the
// same depth-first (Morton) voxel and seed order, the same distance and the same expansion rules.
#include <smx/lccp/organized_supervoxels.h>

#include <pcl/common/eigen.h> // pcl::eigen33: the solver PCL's normals use
#include <pcl/common/point_tests.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

namespace smx::lccp {

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZRGBA>;
using Clock = std::chrono::steady_clock;
constexpr unsigned kKeyBits = 21;

double since(Clock::time_point t0)
{
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Workers kept for one segmentation (starting a thread per step cost as much as a small step).
// run(n, f) calls f(begin, end, chunk) on kChunks contiguous chunks of [0, n) (chunk in order of begin),
// which the caller and the workers take one at a time: a worker that wakes late (the cores are shared with
// other jobs) finds the chunks taken instead of holding up the caller with half the work.
class Team
{
  public:
    static constexpr unsigned kChunks = 16;

    explicit Team(unsigned threads) : size_(std::max(1u, threads))
    {
        for (unsigned t = 1; t < size_; ++t)
            workers_.emplace_back([this] { loop(); });
    }
    ~Team()
    {
        {
            std::lock_guard<std::mutex> l(m_);
            stop_ = true;
        }
        wake_.notify_all();
        for (auto& w : workers_)
            w.join();
    }
    Team(const Team&) = delete;
    Team& operator=(const Team&) = delete;
    unsigned size() const { return size_; }

    template <class F> void run(std::size_t n, F&& f, std::size_t serialBelow = 4096)
    {
        if (size_ < 2 || n < serialBelow) {
            f(std::size_t(0), n, 0u);
            return;
        }
        const std::size_t chunk = (n + kChunks - 1) / kChunks;
        std::function<void(unsigned)> job = [&](unsigned c) {
            const std::size_t b = std::min(n, c * chunk), e = std::min(n, b + chunk);
            if (b < e) f(b, e, c);
        };
        {
            std::lock_guard<std::mutex> l(m_);
            job_ = &job;
            next_.store(0, std::memory_order_relaxed);
            ++generation_;
        }
        wake_.notify_all();
        work(job);
        std::unique_lock<std::mutex> l(m_);
        job_ = nullptr; // a worker not started yet stays out
        done_.wait(l, [&] { return active_ == 0; });
    }

  private:
    void work(const std::function<void(unsigned)>& job)
    {
        for (unsigned c; (c = next_.fetch_add(1, std::memory_order_relaxed)) < kChunks;)
            job(c);
    }

    void loop()
    {
        uint64_t seen = 0;
        for (;;) {
            const std::function<void(unsigned)>* job = nullptr;
            {
                std::unique_lock<std::mutex> l(m_);
                wake_.wait(l, [&] { return stop_ || generation_ != seen; });
                if (stop_) return;
                seen = generation_;
                job = job_;
                if (!job) continue; // the caller has finished it alone
                ++active_;
            }
            work(*job);
            std::lock_guard<std::mutex> l(m_);
            if (--active_ == 0) done_.notify_one();
        }
    }

    unsigned size_;
    std::vector<std::thread> workers_;
    std::mutex m_;
    std::condition_variable wake_, done_;
    const std::function<void(unsigned)>* job_ = nullptr;
    std::atomic<unsigned> next_{0};
    unsigned active_ = 0;
    uint64_t generation_ = 0;
    bool stop_ = false;
};

// Interleaved key bits, x most significant at each level: the order of an octree's depth-first leaves.
uint64_t morton(uint32_t x, uint32_t y, uint32_t z)
{
    auto spread = [](uint64_t v) {
        v &= 0x1fffff;
        v = (v | v << 32) & 0x1f00000000ffffULL;
        v = (v | v << 16) & 0x1f0000ff0000ffULL;
        v = (v | v << 8) & 0x100f00f00f00f00fULL;
        v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
        v = (v | v << 2) & 0x1249249249249249ULL;
        return v;
    };
    return spread(x) << 2 | spread(y) << 1 | spread(z);
}

uint64_t pack(uint32_t x, uint32_t y, uint32_t z)
{
    return (uint64_t(x) << (2 * kKeyBits) | uint64_t(y) << kKeyBits | uint64_t(z)) + 1; // 0 = empty slot
}

// Open-addressing map from packed voxel key to voxel index.
class KeyMap
{
  public:
    explicit KeyMap(std::size_t expected)
    {
        std::size_t cap = 1024;
        shift_ = 54;
        while (cap < 2 * expected)
            cap <<= 1, --shift_;
        keys_.assign(cap, 0);
        values_.assign(cap, -1);
        mask_ = cap - 1;
    }
    int32_t find(uint64_t key) const
    {
        for (std::size_t i = hash(key);; i = (i + 1) & mask_) {
            if (keys_[i] == key) return values_[i];
            if (keys_[i] == 0) return -1;
        }
    }
    // The value for key, inserting `next` if absent (then returns next). Never more than half full.
    int32_t findOrInsert(uint64_t key, int32_t next)
    {
        for (std::size_t i = hash(key);; i = (i + 1) & mask_) {
            if (keys_[i] == key) return values_[i];
            if (keys_[i] == 0) {
                if (2 * (size_ + 1) > keys_.size()) {
                    grow();
                    return findOrInsert(key, next);
                }
                keys_[i] = key;
                values_[i] = next;
                ++size_;
                return next;
            }
        }
    }
    void remap(const std::vector<int32_t>& to)
    {
        for (std::size_t i = 0; i < keys_.size(); ++i)
            if (keys_[i] != 0) values_[i] = to[std::size_t(values_[i])];
    }

  private:
    void grow()
    {
        std::vector<uint64_t> keys(keys_.size() * 2, 0);
        std::vector<int32_t> values(keys.size(), -1);
        keys.swap(keys_), values.swap(values_);
        mask_ = keys_.size() - 1, --shift_;
        for (std::size_t j = 0; j < keys.size(); ++j) {
            if (keys[j] == 0) continue;
            std::size_t i = hash(keys[j]);
            while (keys_[i] != 0)
                i = (i + 1) & mask_;
            keys_[i] = keys[j], values_[i] = values[j];
        }
    }
    // Fibonacci hashing on the top bits: all of x, y and z reach them.
    std::size_t hash(uint64_t k) const { return std::size_t((k * 0x9E3779B97F4A7C15ULL) >> shift_); }
    std::vector<uint64_t> keys_;
    std::vector<int32_t> values_;
    std::size_t mask_ = 0, size_ = 0;
    unsigned shift_ = 54;
};

// Voxel key -> voxel index in bricks of 4 x 4 x 4 keys (a brick's 64 slots in Morton order, one hash lookup
// per brick): a voxel's neighbours and the cells a search walks mostly lie in a few bricks, which the
// caller's Cursor keeps (one entry per parity of the brick coordinates: any 2 x 2 x 2 bricks at once), so
// most lookups are an array read instead of a probe into a table larger than the cache.
class BrickMap
{
  public:
    struct Cursor
    {
        uint64_t brick[8]{}; // packed brick key of slots[i], 0: none
        const int32_t* slots[8]{};
    };

    explicit BrickMap(std::size_t expectedBricks) : bricks_(expectedBricks) {}

    int32_t find(uint32_t x, uint32_t y, uint32_t z, Cursor& c) const
    {
        const uint32_t bx = x >> 2, by = y >> 2, bz = z >> 2;
        const uint64_t b = pack(bx, by, bz);
        const unsigned e = (bx & 1) << 2 | (by & 1) << 1 | (bz & 1);
        if (b != c.brick[e]) {
            const int32_t i = bricks_.find(b);
            c.brick[e] = b;
            c.slots[e] = i < 0 ? nullptr : slots_.data() + std::size_t(i) * 64;
        }
        return c.slots[e] ? c.slots[e][slot(x, y, z)] : -1;
    }
    // The voxel at the key, `next` inserted if there is none (then returns next).
    int32_t findOrInsert(uint32_t x, uint32_t y, uint32_t z, int32_t next)
    {
        const uint64_t b = pack(x >> 2, y >> 2, z >> 2);
        if (b != last_) {
            const int32_t i = bricks_.findOrInsert(b, int32_t(keys_.size()));
            if (std::size_t(i) == keys_.size()) slots_.resize(slots_.size() + 64, -1), keys_.push_back(b);
            last_ = b, lastIndex_ = std::size_t(i) * 64;
        }
        int32_t& v = slots_[lastIndex_ + slot(x, y, z)];
        if (v < 0) v = next;
        return v;
    }
    // The voxels renumbered in the Morton order of their keys (the octree's depth-first leaf order): bricks in
    // the Morton order of their keys, in each its slots. Returns the old number of each new one.
    std::vector<int32_t> renumberInMortonOrder(std::size_t voxels)
    {
        const uint64_t mask = (1ull << kKeyBits) - 1;
        std::vector<std::pair<uint64_t, uint32_t>> order(keys_.size());
        for (std::size_t i = 0; i < keys_.size(); ++i) {
            const uint64_t k = keys_[i] - 1;
            order[i] = {morton(uint32_t(k >> (2 * kKeyBits)), uint32_t((k >> kKeyBits) & mask), uint32_t(k & mask)),
                        uint32_t(i)};
        }
        std::sort(order.begin(), order.end());
        std::vector<int32_t> oldOf;
        oldOf.reserve(voxels);
        for (const auto& [m, brick] : order)
            for (int32_t *v = slots_.data() + std::size_t(brick) * 64, *e = v + 64; v != e; ++v)
                if (*v >= 0) {
                    oldOf.push_back(*v);
                    *v = int32_t(oldOf.size() - 1);
                }
        return oldOf;
    }

  private:
    static unsigned slot(uint32_t x, uint32_t y, uint32_t z)
    {
        return (x & 2) << 4 | (y & 2) << 3 | (z & 2) << 2 | (x & 1) << 2 | (y & 1) << 1 | (z & 1);
    }
    KeyMap bricks_;
    std::vector<int32_t> slots_;
    std::vector<uint64_t> keys_; // per brick its packed key
    uint64_t last_ = 0;
    std::size_t lastIndex_ = 0;
};

// The bounding box PCL's adjacency octree puts round the points (defineBoundingBox + getKeyBitSize).
struct Grid
{
    double min[3]{}, res = 0;
    uint32_t max_key = 0; // (1 << depth) - 1
    bool ok = false;
};

Grid adjacencyGrid(const float lo[3], const float hi[3], float resolution)
{
    Grid g;
    g.res = resolution;
    const float eps = std::numeric_limits<float>::epsilon();
    uint32_t maxVoxels = 2;
    for (int k = 0; k < 3; ++k)
        maxVoxels = std::max(maxVoxels, uint32_t(std::ceil((double(hi[k]) - double(lo[k]) - eps) / g.res)));
    const unsigned depth = unsigned(std::max(0.0, std::ceil(std::log2(double(maxVoxels)) - eps)));
    if (depth > kKeyBits) return g; // more than 2^21 voxels along an axis: not handled here
    const double side = double(1u << depth) * g.res;
    for (int k = 0; k < 3; ++k) {
        g.min[k] = lo[k];
        const double over = (side - (double(hi[k]) - double(lo[k]))) / 2.0;
        if (over > eps) g.min[k] -= over;
    }
    g.max_key = (1u << depth) - 1;
    g.ok = true;
    return g;
}

// The bounding box PCL's seed octree (OctreePointCloudSearch at the seed resolution) ends with after
// adding the voxel centroids one by one in voxel order (adoptBoundingBoxToPoint): its key origin.
struct SeedBox
{
    double min[3]{}, max[3]{}, res = 0;
    unsigned depth = 0;
    bool defined = false;

    void adopt(const float p[3])
    {
        const float eps = std::numeric_limits<float>::epsilon();
        for (;;) {
            bool hiV[3], any = !defined;
            for (int k = 0; k < 3; ++k) {
                hiV[k] = p[k] >= max[k];
                any = any || p[k] < min[k] || hiV[k];
            }
            if (!any) return;
            if (!defined) { // first point: a box of one cell round it, then PCL's oversize to 2 cells
                for (int k = 0; k < 3; ++k)
                    min[k] = p[k] - res / 2, max[k] = p[k] + res / 2;
                uint32_t maxVoxels = 2;
                for (int k = 0; k < 3; ++k)
                    maxVoxels = std::max(maxVoxels, uint32_t(std::ceil((max[k] - min[k] - eps) / res)));
                depth = unsigned(std::max(0.0, std::ceil(std::log2(double(maxVoxels)) - eps)));
                const double side = double(1u << depth) * res;
                for (int k = 0; k < 3; ++k) {
                    const double over = (side - (max[k] - min[k])) / 2.0;
                    if (over > eps) min[k] -= over, max[k] += over;
                }
                defined = true;
                continue;
            }
            const double side = double(1ull << depth) * res;
            for (int k = 0; k < 3; ++k)
                if (!hiV[k]) min[k] -= side;
            ++depth;
            const double grown = double(1ull << depth) * res - eps;
            for (int k = 0; k < 3; ++k)
                max[k] = min[k] + grown;
        }
    }
};

// Moments of a voxel centroid (relative to an origin): n, x, y, z, xx, xy, xz, yy, yz, zz.
using Moments = std::array<double, 10>;

void addMoments(Moments& m, const Moments& a)
{
    for (int i = 0; i < 10; ++i)
        m[i] += a[i];
}

// PCL's computePointNormal on the multiset summarised by m: plane normal (smallest eigenvector of the
// covariance), flipped towards the camera at the origin (flipNormalTowardsViewpoint), normalized.
std::array<float, 3> normalOf(const Moments& m, const std::array<float, 3>& at)
{
    const double n = m[0];
    const double mx = m[1] / n, my = m[2] / n, mz = m[3] / n;
    Eigen::Matrix3f cov;
    cov(0, 0) = float(m[4] / n - mx * mx);
    cov(0, 1) = cov(1, 0) = float(m[5] / n - mx * my);
    cov(0, 2) = cov(2, 0) = float(m[6] / n - mx * mz);
    cov(1, 1) = float(m[7] / n - my * my);
    cov(1, 2) = cov(2, 1) = float(m[8] / n - my * mz);
    cov(2, 2) = float(m[9] / n - mz * mz);
    float value = 0;
    Eigen::Vector3f v;
    pcl::eigen33(cov, value, v);
    if (v[0] * -at[0] + v[1] * -at[1] + v[2] * -at[2] < 0) v = -v;
    const float len = v.norm();
    if (len > 0) v /= len;
    return {v[0], v[1], v[2]};
}

struct Voxels
{
    std::vector<std::array<float, 3>> xyz, rgb, normal;
    // The neighbours of voxel v (the voxel itself among them, in key order dx, dy, dz = -1 .. 1):
    // nbr[nbrStart[v]] .. nbr[nbrStart[v + 1] - 1].
    std::vector<int32_t> nbrStart, nbr;
    std::vector<Moments> moments;
    double origin[3]{};
    std::size_t size() const { return xyz.size(); }
    const int32_t* nbrBegin(std::size_t v) const { return nbr.data() + nbrStart[v]; }
    const int32_t* nbrEnd(std::size_t v) const { return nbr.data() + nbrStart[v + 1]; }
};

// Position and normal of a voxel in one place for the distance (colour kept apart: its weight is 0 in P1/P2).
struct PosNormal
{
    float x, y, z, nx, ny, nz;
};

struct Centroid
{
    std::array<float, 3> xyz{}, rgb{}, normal{}; // zero until the first update, as PCL's helpers start
};

struct Helper
{
    uint32_t label = 0;
    std::vector<int32_t> leaves; // the voxels it owns (PCL's leaves_), stale entries dropped each round
    std::vector<int32_t> pinned; // in PCL's leaves_ without being owned: a seed voxel another seed took too
    Centroid c;
    bool alive = true;
};

class Vccs
{
  public:
    Vccs(const LccpParams& p, unsigned threads) : p_(p), team_(threads) {}

    // The point the voxel key is computed from (PCL's transformFunction when the camera transform is on).
    bool keyPoint(const pcl::PointXYZRGBA& q, float out[3]) const
    {
        if (!pcl::isFinite(q)) return false;
        if (!p_.use_single_camera_transform) {
            out[0] = q.x, out[1] = q.y, out[2] = q.z;
            return true;
        }
        out[0] = q.x / q.z, out[1] = q.y / q.z, out[2] = std::log(q.z);
        return std::isfinite(out[0]) && std::isfinite(out[1]) && std::isfinite(out[2]);
    }

    // Appendix A.1 / VCCS [15]: the voxel cloud of voxel size v (Tab. II).
    // The key bounding box over the pixels (in parallel), then voxel sums in point order (PCL's float sums
    // in the same order), voxels renumbered in octree order.
    bool voxelize(const Cloud& cloud, std::vector<int32_t>& pointVoxel)
    {
        const std::size_t n = cloud.size();
        const unsigned parts = Team::kChunks;
        const float inf = std::numeric_limits<float>::max();
        std::vector<std::array<float, 7>> part(parts, std::array<float, 7>{inf, inf, inf, -inf, -inf, -inf, 0});
        {
            team_.run(n, [&](std::size_t b, std::size_t e, unsigned t) {
                std::array<float, 7> r = part[t];
                float k[3];
                for (std::size_t i = b; i < e; ++i) {
                    if (!keyPoint(cloud[i], k)) continue;
                    r[6] += 1;
                    for (int a = 0; a < 3; ++a)
                        r[a] = std::min(r[a], k[a]), r[3 + a] = std::max(r[3 + a], k[a]);
                }
                part[t] = r;
            });
            for (std::size_t t = 1; t < parts; ++t) {
                for (int a = 0; a < 3; ++a)
                    part[0][a] = std::min(part[0][a], part[t][a]),
                    part[0][3 + a] = std::max(part[0][3 + a], part[t][3 + a]);
                part[0][6] += part[t][6];
            }
        }
        if (part[0][6] < 1) return false;
        grid_ = adjacencyGrid(part[0].data(), part[0].data() + 3, p_.voxel_resolution);
        if (!grid_.ok) return false;
        map_ = std::make_unique<BrickMap>(std::size_t(part[0][6]) / 64 + 64); // grows when half full
        // Each point's voxel key (both threads), then its voxel and the voxel sums in point order (PCL's float
        // sums in the same order).
        std::vector<uint64_t> pointKey(n, 0); // packed key, 0: no voxel
        team_.run(n, [&](std::size_t b, std::size_t e, unsigned) {
            float kp[3];
            for (std::size_t i = b; i < e; ++i) {
                if (!keyPoint(cloud[i], kp)) continue;
                uint32_t k[3];
                for (int a = 0; a < 3; ++a)
                    k[a] = std::min(grid_.max_key, uint32_t((double(kp[a]) - grid_.min[a]) / grid_.res));
                pointKey[i] = pack(k[0], k[1], k[2]);
            }
        });
        std::vector<std::array<float, 6>> sums;
        std::vector<uint32_t> counts;
        std::vector<uint64_t> voxelKey;
        pointVoxel.assign(n, -1);
        const uint64_t mask = (1ull << kKeyBits) - 1;
        for (std::size_t i = 0; i < n; ++i) {
            if (pointKey[i] == 0) continue;
            const uint64_t k = pointKey[i] - 1;
            const int32_t v = map_->findOrInsert(uint32_t(k >> (2 * kKeyBits)), uint32_t((k >> kKeyBits) & mask),
                                                 uint32_t(k & mask), int32_t(sums.size()));
            if (std::size_t(v) == sums.size()) sums.push_back({}), counts.push_back(0), voxelKey.push_back(pointKey[i]);
            const auto& q = cloud[i];
            auto& s = sums[std::size_t(v)];
            s[0] += q.x, s[1] += q.y, s[2] += q.z, s[3] += float(q.r), s[4] += float(q.g), s[5] += float(q.b);
            ++counts[std::size_t(v)];
            pointVoxel[i] = v;
        }
        // Depth-first leaf order of the octree (PCL's voxel indices).
        const std::size_t nv = sums.size();
        const std::vector<int32_t> oldOf = map_->renumberInMortonOrder(nv);
        std::vector<int32_t> newIndex(nv);
        for (std::size_t i = 0; i < nv; ++i)
            newIndex[std::size_t(oldOf[i])] = int32_t(i);
        team_.run(n, [&](std::size_t b, std::size_t e, unsigned) {
            for (std::size_t i = b; i < e; ++i)
                if (pointVoxel[i] >= 0) pointVoxel[i] = newIndex[std::size_t(pointVoxel[i])];
        });
        vox_.xyz.resize(nv);
        vox_.rgb.resize(nv);
        keyOf_.resize(nv);
        for (std::size_t i = 0; i < nv; ++i) {
            const std::size_t v = std::size_t(oldOf[i]);
            const float c = float(counts[v]);
            const auto& s = sums[v];
            vox_.xyz[i] = {s[0] / c, s[1] / c, s[2] / c};
            vox_.rgb[i] = {s[3] / c, s[4] / c, s[5] / c};
            keyOf_[i] = voxelKey[v];
        }
        return true;
    }

    // Appendix A.1: the voxel adjacency under the supervoxel adjacency graph G(V, E) of [15].
    // Octree adjacency: the 26-neighbourhood plus the voxel itself, by key (OctreePointCloudAdjacency).
    void adjacency()
    {
        const std::size_t nv = vox_.size();
        vox_.nbrStart.assign(nv + 1, 0);
        const uint64_t mask = (1ull << kKeyBits) - 1;
        std::vector<std::vector<int32_t>> lists(Team::kChunks); // per chunk, its voxels' lists one after another
        team_.run(nv, [&](std::size_t b, std::size_t e, unsigned t) {
            std::vector<int32_t>& out = lists[t];
            BrickMap::Cursor cursor;
            out.reserve((e - b) * 12);
            for (std::size_t v = b; v < e; ++v) {
                const uint64_t k = keyOf_[v] - 1;
                const int64_t x = int64_t(k >> (2 * kKeyBits)), y = int64_t((k >> kKeyBits) & mask),
                              z = int64_t(k & mask);
                const std::size_t before = out.size();
                for (int64_t dx = -1; dx <= 1; ++dx)
                    for (int64_t dy = -1; dy <= 1; ++dy)
                        for (int64_t dz = -1; dz <= 1; ++dz) {
                            const int64_t a = x + dx, bb = y + dy, cc = z + dz, m = grid_.max_key;
                            if (a < 0 || bb < 0 || cc < 0 || a > m || bb > m || cc > m) continue;
                            const int32_t nb = map_->find(uint32_t(a), uint32_t(bb), uint32_t(cc), cursor);
                            if (nb >= 0) out.push_back(nb);
                        }
                vox_.nbrStart[v + 1] = int32_t(out.size() - before); // a count for now
            }
        });
        for (std::size_t v = 0; v < nv; ++v)
            vox_.nbrStart[v + 1] += vox_.nbrStart[v];
        vox_.nbr.clear();
        vox_.nbr.reserve(std::size_t(vox_.nbrStart[nv]));
        for (const auto& l : lists) // the chunks are consecutive voxel ranges in chunk order
            vox_.nbr.insert(vox_.nbr.end(), l.begin(), l.end());
    }

    // Appendix A.1: the normals n_i come from these voxel normals.
    // Voxel normals (VCCS, PCL's computeVoxelData): the covariance of the voxel, its neighbours and their
    // neighbours, with the multiplicities of PCL's index list, from neighbourhood moment sums.
    void normals()
    {
        const std::size_t nv = vox_.size();
        for (int k = 0; k < 3; ++k)
            vox_.origin[k] = nv ? vox_.xyz[0][k] : 0;
        vox_.moments.resize(nv);
        team_.run(nv, [&](std::size_t b, std::size_t e, unsigned) {
            for (std::size_t v = b; v < e; ++v) {
                const double x = vox_.xyz[v][0] - vox_.origin[0], y = vox_.xyz[v][1] - vox_.origin[1],
                             z = vox_.xyz[v][2] - vox_.origin[2];
                vox_.moments[v] = {1, x, y, z, x * x, x * y, x * z, y * y, y * z, z * z};
            }
        });
        std::vector<Moments> ring(nv); // n itself and N(n): what neighbour n adds to PCL's index list
        team_.run(nv, [&](std::size_t b, std::size_t e, unsigned) {
            for (std::size_t v = b; v < e; ++v) {
                Moments m = vox_.moments[v];
                for (const int32_t* q = vox_.nbrBegin(v); q != vox_.nbrEnd(v); ++q)
                    addMoments(m, vox_.moments[std::size_t(*q)]);
                ring[v] = m;
            }
        });
        vox_.normal.resize(nv);
        team_.run(nv, [&](std::size_t b, std::size_t e, unsigned) {
            for (std::size_t v = b; v < e; ++v) {
                Moments m = vox_.moments[v];
                for (const int32_t* q = vox_.nbrBegin(v); q != vox_.nbrEnd(v); ++q)
                    addMoments(m, ring[std::size_t(*q)]);
                vox_.normal[v] = normalOf(m, vox_.xyz[v]);
            }
        });
    }

    // VCCS [15] refinement (appendix A.1; the authors' example's -refine).
    // VCCS refinement (PCL's refineNormals): normals from the neighbours in the same supervoxel only.
    void refineNormals()
    {
        const std::size_t nv = vox_.size();
        // Per voxel of a supervoxel: its own moments plus those `from` holds for its neighbours in the same
        // supervoxel, given to `store` (two passes: PCL's refineNormals sums the neighbours' neighbourhoods).
        auto sameOwnerSums = [&](const std::vector<Moments>& from, auto&& store) {
            team_.run(nv, [&](std::size_t b, std::size_t e, unsigned) {
                for (std::size_t v = b; v < e; ++v) {
                    const int32_t o = owner_[v];
                    if (o < 0) continue;
                    Moments m = vox_.moments[v];
                    for (const int32_t* q = vox_.nbrBegin(v); q != vox_.nbrEnd(v); ++q)
                        if (owner_[std::size_t(*q)] == o) addMoments(m, from[std::size_t(*q)]);
                    store(v, m);
                }
            });
        };
        std::vector<Moments> ring(nv);
        sameOwnerSums(vox_.moments, [&](std::size_t v, const Moments& m) { ring[v] = m; });
        sameOwnerSums(ring, [&](std::size_t v, const Moments& m) { vox_.normal[v] = normalOf(m, vox_.xyz[v]); });
    }

    // The cells the centroid searches below walk: the voxel grid itself (a voxel's centroid lies in its
    // cell), or, with the camera transform (voxels are cells of x/z, y/z, log z), a Euclidean grid of the
    // voxel size over the centroids.
    void buildSearchGrid()
    {
        const std::size_t nv = vox_.size();
        search_ = {};
        if (!p_.use_single_camera_transform) {
            for (int k = 0; k < 3; ++k)
                search_.min[k] = grid_.min[k];
            search_.res = grid_.res;
            search_.max_key = grid_.max_key;
            return;
        }
        search_.res = p_.voxel_resolution;
        search_.max_key = (1u << kKeyBits) - 1;
        for (int k = 0; k < 3; ++k) {
            float lo = std::numeric_limits<float>::max();
            for (std::size_t v = 0; v < nv; ++v)
                lo = std::min(lo, vox_.xyz[v][k]);
            search_.min[k] = double(lo) - search_.res;
        }
        std::vector<std::pair<uint64_t, int32_t>> keyed(nv);
        for (std::size_t v = 0; v < nv; ++v) {
            uint32_t k[3];
            for (int a = 0; a < 3; ++a)
                k[a] = std::min(search_.max_key, uint32_t((double(vox_.xyz[v][a]) - search_.min[a]) / search_.res));
            keyed[v] = {pack(k[0], k[1], k[2]), int32_t(v)};
        }
        std::sort(keyed.begin(), keyed.end());
        search_.cells = std::make_unique<KeyMap>(nv + 16);
        for (std::size_t i = 0; i < nv; ++i) {
            if (i == 0 || keyed[i].first != keyed[i - 1].first) {
                search_.cells->findOrInsert(keyed[i].first, int32_t(search_.start.size()));
                search_.start.push_back(int32_t(i));
            }
            search_.items.push_back(keyed[i].second);
        }
        search_.start.push_back(int32_t(nv));
    }

    // f(voxel) for the voxels whose centroids lie in search cell (a, b, c).
    template <class F> void forCell(int64_t a, int64_t b, int64_t c, BrickMap::Cursor& cursor, F&& f) const
    {
        const int64_t m = search_.max_key;
        if (a < 0 || b < 0 || c < 0 || a > m || b > m || c > m) return;
        if (!search_.cells) {
            const int32_t v = map_->find(uint32_t(a), uint32_t(b), uint32_t(c), cursor);
            if (v >= 0) f(v);
            return;
        }
        const int32_t cell = search_.cells->find(pack(uint32_t(a), uint32_t(b), uint32_t(c)));
        if (cell < 0) return;
        for (int32_t i = search_.start[std::size_t(cell)]; i < search_.start[std::size_t(cell) + 1]; ++i)
            f(search_.items[std::size_t(i)]);
    }

    // The voxel centroid nearest to q (the kd-tree search of PCL's seeding), searched shell by shell of
    // cells round q's cell; -1 if there is none within 64 cells.
    int32_t nearestVoxel(const std::array<float, 3>& q) const
    {
        int64_t c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = int64_t(std::floor((double(q[k]) - search_.min[k]) / search_.res));
        int32_t best = -1;
        float bestD = std::numeric_limits<float>::max();
        BrickMap::Cursor cursor;
        auto consider = [&](int32_t v) {
            const auto& p = vox_.xyz[std::size_t(v)];
            const float d =
                (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            if (d < bestD || (d == bestD && v < best)) bestD = d, best = v;
        };
        for (int64_t r = 0; r <= 64; ++r) {
            for (int64_t dx = -r; dx <= r; ++dx)
                for (int64_t dy = -r; dy <= r; ++dy)
                    for (int64_t dz = -r; dz <= r; ++dz) {
                        if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) != r) {
                            dz = r - 1; // skip the inside of the shell
                            continue;
                        }
                        forCell(c[0] + dx, c[1] + dy, c[2] + dz, cursor, consider);
                    }
            // Every centroid beyond this shell lies outside the block of cells c +- r: stop if the best is
            // nearer than that block's nearest face.
            double reach = std::numeric_limits<double>::max();
            for (int k = 0; k < 3; ++k) {
                const double lo = double(c[k] - r) * search_.res + search_.min[k];
                const double hi = double(c[k] + r + 1) * search_.res + search_.min[k];
                reach = std::min({reach, double(q[k]) - lo, hi - double(q[k])});
            }
            if (best >= 0 && double(bestD) <= reach * reach) break;
        }
        return best;
    }

    // Voxel centroids within `radius` of voxel v (PCL's radius search, for the seed's support check).
    std::size_t countWithin(std::size_t v, float radius) const
    {
        const auto& q = vox_.xyz[v];
        const int64_t r = int64_t(std::ceil(radius / search_.res)) + 1;
        int64_t c[3];
        for (int k = 0; k < 3; ++k)
            c[k] = int64_t(std::floor((double(q[k]) - search_.min[k]) / search_.res));
        std::size_t n = 0;
        BrickMap::Cursor cursor;
        auto count = [&](int32_t w) {
            const auto& p = vox_.xyz[std::size_t(w)];
            const float d =
                (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]);
            if (d <= radius * radius) ++n;
        };
        for (int64_t dx = -r; dx <= r; ++dx)
            for (int64_t dy = -r; dy <= r; ++dy)
                for (int64_t dz = -r; dz <= r; ++dz)
                    forCell(c[0] + dx, c[1] + dy, c[2] + dz, cursor, count);
        return n;
    }

    // VCCS [15] seeding on a grid of the supervoxel size s (appendix A.1, Tab. II).
    // VCCS seeding (PCL's selectInitialSupervoxelSeeds): one seed per occupied cell of a grid of the
    // seed resolution (in the seed octree's order), the voxel nearest its centre, kept if enough voxels
    // lie within half the seed size.
    std::vector<int32_t> seeds()
    {
        const std::size_t nv = vox_.size();
        SeedBox box;
        box.res = p_.seed_resolution;
        for (std::size_t v = 0; v < nv; ++v)
            box.adopt(vox_.xyz[v].data());
        std::vector<uint64_t> cells(nv);
        for (std::size_t v = 0; v < nv; ++v) {
            uint32_t k[3];
            for (int a = 0; a < 3; ++a)
                k[a] = uint32_t((double(vox_.xyz[v][a]) - box.min[a]) / box.res);
            cells[v] = morton(k[0], k[1], k[2]);
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        auto unspread = [](uint64_t v) {
            uint32_t out = 0;
            for (unsigned i = 0; i < kKeyBits; ++i)
                out |= uint32_t((v >> (3 * i)) & 1u) << i;
            return out;
        };
        const float radius = 0.5f * p_.seed_resolution;
        const float minPoints = 0.05f * radius * radius * 3.1415926536f / (p_.voxel_resolution * p_.voxel_resolution);
        std::vector<int32_t> chosen(cells.size(), -1); // per cell, independent of the others: both threads
        team_.run(
            cells.size(),
            [&](std::size_t b, std::size_t e, unsigned) {
                for (std::size_t i = b; i < e; ++i) {
                    const uint64_t m = cells[i];
                    const uint32_t k[3] = {unspread(m >> 2), unspread(m >> 1), unspread(m)};
                    std::array<float, 3> centre;
                    for (int a = 0; a < 3; ++a)
                        centre[a] = float((double(k[a]) + 0.5f) * box.res + box.min[a]);
                    const int32_t v = nearestVoxel(centre);
                    if (v < 0) continue;
                    if (minPoints < 1.0f || float(countWithin(std::size_t(v), radius)) > minPoints) chosen[i] = v;
                }
            },
            256);
        std::vector<int32_t> out;
        out.reserve(cells.size());
        for (int32_t v : chosen)
            if (v >= 0) out.push_back(v);
        return out;
    }

    // VCCS distance D (appendix A.1 weights: colour w_c, spatial w_s over the seed size, normal w_n).
    float distance(const Centroid& c, std::size_t v) const
    {
        const auto& x = vox_.xyz[v];
        const auto& n = vox_.normal[v];
        const auto& rgb = vox_.rgb[v];
        const float spatial = std::sqrt((c.xyz[0] - x[0]) * (c.xyz[0] - x[0]) + (c.xyz[1] - x[1]) * (c.xyz[1] - x[1]) +
                                        (c.xyz[2] - x[2]) * (c.xyz[2] - x[2])) /
                              p_.seed_resolution;
        const float colour =
            std::sqrt((c.rgb[0] - rgb[0]) * (c.rgb[0] - rgb[0]) + (c.rgb[1] - rgb[1]) * (c.rgb[1] - rgb[1]) +
                      (c.rgb[2] - rgb[2]) * (c.rgb[2] - rgb[2])) /
            255.0f;
        const float normal = 1.0f - std::abs(c.normal[0] * n[0] + c.normal[1] * n[1] + c.normal[2] * n[2]);
        return normal * p_.normal_importance + colour * p_.color_importance + spatial * p_.spatial_importance;
    }

    // PCL's addLeaf: when two seeds are the same voxel, the later one owns it but the earlier one keeps
    // it among its leaves (it grows from it and counts it) until it takes it itself.
    void addLeaf(std::size_t h, int32_t v)
    {
        const std::size_t i = std::size_t(v);
        if (owner_[i] >= 0 && owner_[i] != int32_t(h)) {
            helpers_[std::size_t(owner_[i])].pinned.push_back(v);
            pinned_[i] = owner_[i];
        }
        helpers_[h].leaves.push_back(v);
        owner_[i] = int32_t(h);
    }

    // One VCCS flow-constrained expansion step of helper h: neighbours of its voxels it is nearer to
    // than their current owner become its own (PCL's SupervoxelHelper::expand). A neighbour reached from
    // several of its voxels gets the same distance each time: it is computed once. `tag_` == this step's
    // visit marks both what needs no distance: the voxels it owns (every owned voxel is among its leaves)
    // and those met already. Each neighbour's decision reads only its own distance and the step's
    // centroid, so the neighbours are first listed in the order PCL meets them, then decided, both
    // without branches (the outcome of either test is too irregular to predict).
    void expand(std::size_t h)
    {
        Helper& hp = helpers_[h];
        const int32_t me = int32_t(h);
        const uint32_t visit = ++visit_;
        int32_t* owner = owner_.data();
        int32_t* pinned = pinned_.data();
        float* dist = dist_.data();
        uint32_t* tag = tag_.data();
        // PCL grows from the leaves it has when the step begins (not from ones it takes back during it).
        std::size_t k = 0;
        for (int32_t v : hp.leaves)
            if (owner[std::size_t(v)] == me) { // else stolen by another helper since
                hp.leaves[k++] = v;
                tag[std::size_t(v)] = visit;
            }
        hp.leaves.resize(k);
        pinnedNow_.clear();
        for (int32_t v : hp.pinned)
            if (pinned[std::size_t(v)] == me) pinnedNow_.push_back(v);
        int32_t* cand = cand_.data(); // one slot more than voxels: the last write may be no candidate
        std::size_t n = 0;
        auto collect = [&](int32_t v) {
            for (const int32_t* q = vox_.nbrBegin(std::size_t(v)); q != vox_.nbrEnd(std::size_t(v)); ++q) {
                const std::size_t i = std::size_t(*q);
                cand[n] = *q;
                n += tag[i] != visit;
                tag[i] = visit;
            }
        };
        for (int32_t v : hp.leaves)
            collect(v);
        for (int32_t v : pinnedNow_)
            collect(v);
        const bool colour = p_.color_importance != 0.0f;
        const float wn = p_.normal_importance, ws = p_.spatial_importance, seedSize = p_.seed_resolution;
        const Centroid c = hp.c;
        const PosNormal* packed = packed_.data();
        hp.leaves.resize(k + n);
        int32_t* taken = hp.leaves.data() + k;
        std::size_t t = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const std::size_t i = std::size_t(cand[j]);
            const PosNormal& pn = packed[i];
            const float dx = c.xyz[0] - pn.x, dy = c.xyz[1] - pn.y, dz = c.xyz[2] - pn.z;
            // Appendix A.1: D = w_c D_c + w_s D_s / seed size + w_n (1 - |n_c . n_v|).
            float d = (1.0f - std::abs(c.normal[0] * pn.nx + c.normal[1] * pn.ny + c.normal[2] * pn.nz)) * wn +
                      std::sqrt(dx * dx + dy * dy + dz * dz) / seedSize * ws;
            if (colour) d = distance(c, i);
            const bool take = d < dist[i];
            dist[i] = take ? d : dist[i];
            owner[i] = take ? me : owner[i];
            pinned[i] = take && pinned[i] == me ? -1 : pinned[i];
            taken[t] = cand[j];
            t += take;
        }
        hp.leaves.resize(k + t);
    }

    // Leaves still owned, each once; the centroid of xyz, colour and normal (PCL's updateCentroid).
    void compactAndUpdate(std::size_t h)
    {
        Helper& hp = helpers_[h];
        const int32_t me = int32_t(h);
        std::size_t k = 0;
        for (int32_t v : hp.leaves) {
            if (owner_[std::size_t(v)] != me || mark_[std::size_t(v)] == stamp_) continue;
            mark_[std::size_t(v)] = stamp_;
            hp.leaves[k++] = v;
        }
        hp.leaves.resize(k);
        std::size_t pk = 0;
        for (int32_t v : hp.pinned)
            if (pinned_[std::size_t(v)] == me) hp.pinned[pk++] = v;
        hp.pinned.resize(pk);
        k += pk;
        if (k == 0) {
            hp.alive = false;
            return;
        }
        double s[9]{};
        auto add = [&](int32_t v) {
            const PosNormal& pn = packed_[std::size_t(v)];
            s[0] += pn.nx, s[1] += pn.ny, s[2] += pn.nz, s[3] += pn.x, s[4] += pn.y, s[5] += pn.z;
        };
        for (int32_t v : hp.leaves)
            add(v);
        for (int32_t v : hp.pinned)
            add(v);
        if (p_.color_importance != 0.0f) // the colour centroid is read by the distance only then
            for (const auto* list : {&hp.leaves, &hp.pinned})
                for (int32_t v : *list)
                    for (int a = 0; a < 3; ++a)
                        s[6 + a] += vox_.rgb[std::size_t(v)][a];
        const double len = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2]);
        for (int a = 0; a < 3; ++a) {
            hp.c.normal[a] = len > 0 ? float(s[a] / len) : 0.0f;
            hp.c.xyz[a] = float(s[3 + a] / double(k));
            hp.c.rgb[a] = float(s[6 + a] / double(k));
        }
    }

    // PCL's expandSupervoxels(depth): depth - 1 rounds, each helper in seed order, then the centroids.
    void expandAll(int depth)
    {
        packed_.resize(vox_.size());
        for (std::size_t v = 0; v < vox_.size(); ++v)
            packed_[v] = {vox_.xyz[v][0],    vox_.xyz[v][1],    vox_.xyz[v][2],
                          vox_.normal[v][0], vox_.normal[v][1], vox_.normal[v][2]};
        for (int i = 1; i < depth; ++i) {
            for (std::size_t h = 0; h < helpers_.size(); ++h)
                if (helpers_[h].alive) expand(h);
            ++stamp_; // one stamp for the round: each voxel has one owner
            for (std::size_t h = 0; h < helpers_.size(); ++h)
                if (helpers_[h].alive) compactAndUpdate(h);
        }
    }

    void resetOwnership()
    {
        const std::size_t nv = vox_.size();
        owner_.assign(nv, -1);
        pinned_.assign(nv, -1);
        dist_.assign(nv, std::numeric_limits<float>::max());
    }

    // Every voxel unowned, each helper restarted at the voxel nearest its centroid (reseedSupervoxels).
    void reseed()
    {
        resetOwnership();
        std::vector<int32_t> nearest(helpers_.size(), -1); // per helper, independent: both threads
        team_.run(
            helpers_.size(),
            [&](std::size_t b, std::size_t e, unsigned) {
                for (std::size_t h = b; h < e; ++h)
                    if (helpers_[h].alive) nearest[h] = nearestVoxel(helpers_[h].c.xyz);
            },
            256);
        for (std::size_t h = 0; h < helpers_.size(); ++h) {
            if (!helpers_[h].alive) continue;
            helpers_[h].leaves.clear();
            helpers_[h].pinned.clear();
            const int32_t v = nearest[h];
            if (v < 0) {
                helpers_[h].alive = false;
                continue;
            }
            addLeaf(h, v);
        }
    }

    // Appendix A.1: the supervoxel adjacency graph, owners of adjacent voxels (getSupervoxelAdjacency), pairs
    // a < b ascending. Each supervoxel's voxels are its helper's leaves after the last round: both threads.
    void supervoxelAdjacency(const std::vector<int32_t>& index, SupervoxelSet& out)
    {
        std::vector<std::vector<std::pair<uint32_t, uint32_t>>> parts(Team::kChunks);
        team_.run(
            helpers_.size(),
            [&](std::size_t hb, std::size_t he, unsigned t) {
                std::vector<int32_t> seen(out.labels.size(), -1); // the last supervoxel that listed it
                std::vector<uint32_t> bs;
                for (std::size_t h = hb; h < he; ++h) {
                    const int32_t a = index[h];
                    if (a < 0) continue;
                    bs.clear();
                    for (int32_t v : helpers_[h].leaves)
                        for (const int32_t* q = vox_.nbrBegin(std::size_t(v)); q != vox_.nbrEnd(std::size_t(v)); ++q) {
                            const int32_t b = out.voxel_owner[std::size_t(*q)];
                            if (b > a && seen[std::size_t(b)] != a) seen[std::size_t(b)] = a, bs.push_back(uint32_t(b));
                        }
                    std::sort(bs.begin(), bs.end());
                    for (uint32_t b : bs)
                        parts[t].emplace_back(uint32_t(a), b);
                }
            },
            256);
        for (const auto& part : parts) // chunks in helper order: a ascending
            out.adjacency.insert(out.adjacency.end(), part.begin(), part.end());
    }

    SupervoxelSet run(const Cloud& cloud)
    {
        SupervoxelSet out;
        auto t0 = Clock::now();
        if (!voxelize(cloud, out.point_voxel)) {
            out.warning = "the cloud could not be voxelized (no finite point, or too large for the voxel grid)";
            out.point_voxel.assign(cloud.size(), -1);
            return out;
        }
        adjacency();
        out.seconds_voxels = since(t0);
        t0 = Clock::now();
        normals();
        out.seconds_normals = since(t0);
        t0 = Clock::now();
        buildSearchGrid();
        const std::vector<int32_t> seedVoxels = seeds();
        out.seconds_seeds = since(t0);
        t0 = Clock::now();
        const std::size_t nv = vox_.size();
        resetOwnership();
        tag_.assign(nv, 0);
        cand_.resize(nv + 1);
        mark_.assign(nv, 0);
        helpers_.resize(seedVoxels.size());
        for (std::size_t i = 0; i < seedVoxels.size(); ++i) {
            helpers_[i].label = uint32_t(i + 1);
            addLeaf(i, seedVoxels[i]);
        }
        const int depth = static_cast<int>(1.8f * p_.seed_resolution / p_.voxel_resolution);
        expandAll(depth);
        for (int it = 0; it < p_.supervoxel_refinement; ++it) {
            refineNormals();
            reseed();
            expandAll(depth);
        }
        // Supervoxels in seed order; voxel owners renumbered to them.
        std::vector<int32_t> index(helpers_.size(), -1);
        for (std::size_t h = 0; h < helpers_.size(); ++h) {
            if (!helpers_[h].alive) continue;
            index[h] = int32_t(out.labels.size());
            out.labels.push_back(helpers_[h].label);
            out.centroids.push_back(helpers_[h].c.xyz);
            out.normals.push_back(helpers_[h].c.normal);
        }
        out.voxel_owner.assign(nv, -1);
        team_.run(nv, [&](std::size_t b, std::size_t e, unsigned) {
            for (std::size_t v = b; v < e; ++v)
                if (owner_[v] >= 0) out.voxel_owner[v] = index[std::size_t(owner_[v])];
        });
        supervoxelAdjacency(index, out);
        out.voxels = nv;
        out.voxel_centroids = std::move(vox_.xyz); // the last use of the voxels
        out.voxel_normals = std::move(vox_.normal);
        out.seed_voxels = seedVoxels;
        out.seconds_expand = since(t0);
        return out;
    }

  private:
    const LccpParams& p_;
    Team team_;
    Grid grid_;
    std::unique_ptr<BrickMap> map_;
    struct SearchGrid
    {
        double min[3]{}, res = 0;
        uint32_t max_key = 0;
        std::unique_ptr<KeyMap> cells; // key -> cell; null: the voxel grid, one voxel a cell
        std::vector<int32_t> start, items;
    } search_;
    std::vector<uint64_t> keyOf_;
    Voxels vox_;
    // Per voxel, what the expansion reads and writes (PCL's VoxelData owner_ and distance_): its helper (-1:
    // none), the distance to that helper's centroid when it took it, a helper that has it among its leaves
    // without owning it (see addLeaf; -1: none), and the last expand() step that needs no distance for it.
    std::vector<int32_t> owner_, pinned_;
    std::vector<float> dist_;
    std::vector<uint32_t> tag_;
    std::vector<uint32_t> mark_;
    uint32_t stamp_ = 0, visit_ = 0;
    std::vector<PosNormal> packed_;
    std::vector<int32_t> pinnedNow_, cand_;
    std::vector<Helper> helpers_;
};

} // namespace

SupervoxelSet organizedSupervoxels(const Cloud& cloud, const LccpParams& params, unsigned threads)
{
    return Vccs(params, std::max(1u, threads)).run(cloud);
}

} // namespace smx::lccp
