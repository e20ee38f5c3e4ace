#include <smx/ecsad/ecsad_estimation.h>

#include <smx/perception/point_search.h>

#include <pcl/filters/uniform_sampling.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace smx::ecsad {

using perception::PointSearch;

namespace {

int threads(int wanted)
{
    return wanted > 0 ? wanted : omp_get_num_procs();
}

} // namespace

std::vector<float> EcsadPoint::orientedValues() const
{
    if (!normal_flipped) return ecsad.values;
    std::vector<float> v = ecsad.values;
    for (float& s : v)
        s = 2 * 3.14159265358979f - s;
    return v;
}

EcsadEstimation::EcsadEstimation(EstimationParams params)
{
    setParams(params);
}

void EcsadEstimation::setParams(const EstimationParams& params)
{
    if (params.keep_nearest < 0)
        throw std::invalid_argument("ECSAD keep_nearest " + std::to_string(params.keep_nearest) + " is negative");
    if (params.threads < 0)
        throw std::invalid_argument("ECSAD threads " + std::to_string(params.threads) + " is negative (0: one per core)");
    if (!(params.resolution >= 0))
        throw std::invalid_argument("ECSAD resolution " + std::to_string(params.resolution) + " m is negative");
    if (!(params.radius() > 0))
        throw std::invalid_argument("ECSAD support radius " + std::to_string(params.radius()) +
                                    " m is not positive (set resolution or support_radius)");
    checkParams(params.descriptor);
    params_ = params;
}

void EcsadEstimation::compute(EcsadCloud& out) const
{
    if (!input_) throw std::invalid_argument("ECSAD: no input cloud (setInputCloud)");
    auto finite = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const auto& p : input_->points)
        if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(p);
    out.points.clear();
    out.descriptors.clear();
    out.nearest.clear();
    out.nearest_k = 0;
    if (finite->empty()) return;
    // Section 3: "the input point cloud is down-sampled to a uniform resolution".
    if (params_.resolution > 0) {
        pcl::UniformSampling<pcl::PointXYZ> us;
        us.setInputCloud(finite);
        us.setRadiusSearch(params_.resolution);
        us.filter(out.points);
    } else {
        out.points = *finite;
    }
    auto sampled = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>(out.points);
    const PointSearch tree(*sampled); // unsorted: the order of the support does not matter
    const float radius = params_.radius();
    out.descriptors.resize(sampled->size());
    const long n = static_cast<long>(sampled->size());
    const size_t keep = static_cast<size_t>(std::max(0, params_.keep_nearest));
    out.nearest_k = static_cast<int>(keep);
    out.nearest.assign(keep * sampled->size(), -1);
#pragma omp parallel num_threads(threads(params_.threads))
    {
        std::vector<int> index;
        std::vector<float> distance;
        std::vector<Eigen::Vector3f> support;
        std::vector<std::pair<float, int>> closest;
#pragma omp for schedule(dynamic, 256)
        for (long k = 0; k < n; ++k) {
            const size_t i = static_cast<size_t>(k);
            const Eigen::Vector3f c = (*sampled)[i].getVector3fMap();
            tree.radius(c, radius, index, distance);
            if (keep > 0) {
                closest.clear();
                for (size_t j = 0; j < index.size(); ++j)
                    closest.emplace_back(distance[j], index[j]);
                const size_t m = std::min(keep, closest.size());
                std::partial_sort(closest.begin(), closest.begin() + static_cast<std::ptrdiff_t>(m), closest.end());
                for (size_t j = 0; j < m; ++j)
                    out.nearest[i * keep + j] = closest[j].second;
            }
            support.clear();
            for (int j : index)
                support.push_back((*sampled)[static_cast<size_t>(j)].getVector3fMap());
            EcsadPoint& d = out.descriptors[i];
            if (static_cast<int>(support.size()) - 1 < params_.min_support) continue;
            d.ecsad = describe(c, support, radius, params_.descriptor);
            // Section 3: scene normals rotated "towards a viewpoint".
            d.normal_flipped = d.ecsad.frame.z.dot(params_.viewpoint - c) < 0;
            d.normal = d.normal_flipped ? Eigen::Vector3f(-d.ecsad.frame.z) : d.ecsad.frame.z;
            d.valid = true;
        }
    }
}

} // namespace smx::ecsad
