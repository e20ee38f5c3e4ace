// Recognition triggers pose estimation (Mustafa et al., section V): the recognized object's nearest
// training instance (by the L1 distance of the signatures) aligned to the scene's textlets -- the
// pre-rejective RANSAC of Buch et al. 2013 (PCL's SampleConsensusPrerejective on FPFH of the textlets),
// then ICP.
#pragma once

#include <smx/multiview/recognizer.h>

#include <string>
#include <vector>

namespace smx::multiview {

struct Instance // a training sample kept for the pose
{
    int object = 0;
    std::vector<Textlet> textlets; // the training scene's frame
    Signature signature;
    Eigen::Isometry3f object_pose = Eigen::Isometry3f::Identity(); // the object in that frame (training truth)
};

struct InstancePoseParams
{
    float feature_radius = 0.03f;      // m: FPFH of the textlets (about three textlets across)
    float inlier_distance = 0.008f;    // m: a textlet fits within this of a scene textlet
    float inlier_fraction = 0.5f;      // of the instance's textlets, for RANSAC to accept
    int iterations = 20000;            // RANSAC
    int icp_iterations = 30;
    unsigned seed = 1;
};

struct InstancePose
{
    bool ok = false;
    std::string error;
    int instance = -1;                                   // index into the instances
    Eigen::Isometry3f pose = Eigen::Isometry3f::Identity(); // the instance's frame -> the scene's
    float inlier_fraction = 0;                           // after ICP
    double seconds = 0;
};

// The nearest instance of `object` and its pose in `scene`. Not ok (with the reason) when no instance
// of the object is there, the scene has too few textlets, or RANSAC finds no pose.
InstancePose estimateInstancePose(const std::vector<Instance>& instances, int object, const Description& scene,
                                  const InstancePoseParams& params = {});

} // namespace smx::multiview
