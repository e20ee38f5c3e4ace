#include <smx/multiview/instance_pose.h>

#include <pcl/features/fpfh.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/sample_consensus_prerejective.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace smx::multiview {

namespace {

using Cloud = pcl::PointCloud<pcl::PointNormal>;
using Features = pcl::PointCloud<pcl::FPFHSignature33>;

Cloud::Ptr cloudOf(const std::vector<Textlet>& textlets)
{
    auto c = pcl::make_shared<Cloud>();
    for (const Textlet& t : textlets) {
        pcl::PointNormal p;
        p.getVector3fMap() = t.position;
        p.getNormalVector3fMap() = t.normal;
        c->push_back(p);
    }
    return c;
}

Features::Ptr fpfhOf(const Cloud::Ptr& c, float radius)
{
    pcl::FPFHEstimation<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> fe;
    fe.setInputCloud(c);
    fe.setInputNormals(c);
    fe.setRadiusSearch(radius);
    auto out = pcl::make_shared<Features>();
    fe.compute(*out);
    return out;
}

} // namespace

InstancePose estimateInstancePose(const std::vector<Instance>& instances, int object, const Description& scene,
                                  const InstancePoseParams& p)
{
    const auto t0 = std::chrono::steady_clock::now();
    InstancePose r;
    if (!scene.ok || scene.textlets.size() < 3) {
        r.error = "the scene has " + std::to_string(scene.textlets.size()) + " textlets";
        return r;
    }
    // Section V: the pose from the training instance nearest to what is seen.
    float best = std::numeric_limits<float>::max();
    const std::vector<float> seen = scene.signature.features(Cue::Combined);
    for (size_t i = 0; i < instances.size(); ++i)
        if (instances[i].object == object) {
            const float d = l1Distance(instances[i].signature.features(Cue::Combined), seen);
            if (d < best) best = d, r.instance = static_cast<int>(i);
        }
    if (r.instance < 0) {
        r.error = "no training instance of object " + std::to_string(object);
        return r;
    }
    const Cloud::Ptr source = cloudOf(instances[static_cast<size_t>(r.instance)].textlets), target = cloudOf(scene.textlets);
    const Features::Ptr fs = fpfhOf(source, p.feature_radius), ft = fpfhOf(target, p.feature_radius);
    std::srand(p.seed); // SampleConsensusPrerejective draws with rand()
    pcl::SampleConsensusPrerejective<pcl::PointNormal, pcl::PointNormal, pcl::FPFHSignature33> align;
    align.setInputSource(source);
    align.setSourceFeatures(fs);
    align.setInputTarget(target);
    align.setTargetFeatures(ft);
    align.setMaximumIterations(p.iterations);
    align.setNumberOfSamples(3);
    align.setCorrespondenceRandomness(3);
    align.setSimilarityThreshold(0.9f); // the pre-rejection: edge lengths within 10 %
    align.setMaxCorrespondenceDistance(p.inlier_distance);
    align.setInlierFraction(p.inlier_fraction);
    Cloud aligned;
    align.align(aligned);
    if (!align.hasConverged()) {
        r.error = "no pose with " + std::to_string(static_cast<int>(100 * p.inlier_fraction)) + " % of the textlets fitting";
        r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return r;
    }
    pcl::IterativeClosestPoint<pcl::PointNormal, pcl::PointNormal> icp;
    icp.setInputSource(source);
    icp.setInputTarget(target);
    icp.setMaxCorrespondenceDistance(p.inlier_distance);
    icp.setMaximumIterations(p.icp_iterations);
    icp.align(aligned, align.getFinalTransformation());
    const Eigen::Matrix4f T = icp.hasConverged() ? icp.getFinalTransformation() : align.getFinalTransformation();
    r.pose = Eigen::Isometry3f(T);
    pcl::KdTreeFLANN<pcl::PointNormal> tree;
    tree.setInputCloud(target);
    std::vector<int> nn(1);
    std::vector<float> d2(1);
    size_t in = 0;
    for (const auto& q : source->points) {
        pcl::PointNormal m;
        m.getVector3fMap() = r.pose * q.getVector3fMap();
        if (tree.nearestKSearch(m, 1, nn, d2) > 0 && d2[0] <= p.inlier_distance * p.inlier_distance) ++in;
    }
    r.inlier_fraction = static_cast<float>(in) / static_cast<float>(source->size());
    r.ok = true;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

} // namespace smx::multiview
