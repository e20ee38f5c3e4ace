// Estimating a hypothesis's motion and verifying, correcting and extending it after a push
// (Schiebener et al., sections IV-A and IV-B).
#pragma once

#include <smx/push_verifier/change_detection.h>
#include <smx/push_verifier/rgbd_cloud.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>

namespace smx::push_verifier {

struct MotionParams
{
    float maxColorDistanceM = 0.10f;   // section IV-A: the maximal colour distance is worth 10 cm
    float correspondenceRadius = 0.05f;  // m; neighbours searched this far (exact when the best is closer)
    float gridCell = 0.01f;            // m; cell of the neighbour search grid
    size_t maxIcpPoints = 800;         // hypothesis points used for the motion estimate (evenly sampled)
    size_t coarseIcpPoints = 300;      // ... of them, to compare the initial poses (coarseIterations each)
    int coarseIterations = 15;
    int maxIterations = 40;
    double minImprovement = 1e-4;      // relative reduction of the mean distance that continues ICP
    float refineFactor = 2.0f;         // section IV-A refinement: drop points farther than this x mean
    float minMotion = 0.03f;           // m; footnote 3: "a threshold of 3 cm turned out to be definitely safe"
    float maxMeanDistance = 0.02f;     // m (cartesian + colour); "the match must be good"
    double minChangedFraction = 0.5;   // "the relocalized hypothesis must lie mostly in image regions that have changed"
    float pointDistance = 0.015f;      // m; a verified point matches its neighbour at most this well
    float extensionRadius = 0.01f;     // m; candidates this close to verified points are added ...
    int extensionSteps = 10;            // ... and, through the changed region, this many steps on
    // Unicoloured objects change little inside when they move less than their own extent, so the
    // changed region misses part of them. The extension also steps to a point of the same colour
    // (normalized RGB within this distance of the point it is reached from) that is off the table:
    // a candidate, which the next push verifies or discards (section IV-B). 0 turns it off.
    float extensionColorDistance = 0.08f;
    float minBrightness = 30.0f;        // r+g+b below this: too dark for a colour to count
    // The table plane (unit normal `tableUp` towards the camera, a point on it); points closer to it
    // than tableDistance are not candidates by colour. tableUp zero: no table known.
    Eigen::Vector3f tableUp = Eigen::Vector3f::Zero();
    Eigen::Vector3f tablePoint = Eigen::Vector3f::Zero();
    float tableDistance = 0.01f;        // m
    // A candidate must have moved with the object: taken back by the inverse of the estimated
    // motion, it lands where the cloud before the push saw the same surface (depth within this, colour
    // within extensionColorDistance), or where that cloud could not see it (hidden behind something
    // nearer, no measurement, outside the image). Organized clouds only.
    float backCheckDepth = 0.015f;      // m; at least 3 sigma of the Kinect noise
    float backCheckRadius = 0.004f;     // m; any pixel this close to where it lands will do (motion error)
    bool backCheck = true;
};

struct MotionEstimate
{
    Eigen::Isometry3f transform = Eigen::Isometry3f::Identity();  // before -> after
    double meanDistance = 0;  // mean combined distance of the matched points
    size_t matched = 0;       // source points with a neighbour within the radius
    double score = 0;         // mean distance with unmatched points counted at the radius: lower is better
    float motion = 0;         // largest displacement of a hypothesis point, m
};

// ICP on the combined cartesian + normalized-RGB distance, from one initial pose.
MotionEstimate icp(const RgbdCloud& before, const std::vector<uint32_t>& points, const RgbdCloud& after,
                   const Eigen::Isometry3f& initial, const MotionParams& p);

// Section IV-A: ICP from several initial poses (the original one and `initialGuesses`), the best
// refined on its inliers.
MotionEstimate estimateMotion(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after,
                              const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p);

struct Verification
{
    bool accepted = false;
    const char* reason = "";            // why not, when not accepted
    MotionEstimate motion;
    std::vector<uint32_t> verified;     // points of `after` confirmed as the object's
    std::vector<uint32_t> candidates;   // points of `after` added near verified ones, to be confirmed
    Hypothesis next;                    // verified + candidates: the hypothesis in the new cloud
};

// Section IV-B: accept the motion (large enough, good match, mostly in changed regions), verify
// each point, drop the false ones, extend with candidates inside the changed regions.
Verification verify(const RgbdCloud& before, const Hypothesis& h, const RgbdCloud& after, const ChangeResult& change,
                    const std::vector<Eigen::Isometry3f>& initialGuesses, const MotionParams& p);

class PointGrid;

// The same, for several hypotheses against one cloud after the push: its neighbour grid is built once.
class MotionEstimator
{
  public:
    MotionEstimator(const RgbdCloud& after, const MotionParams& p);
    ~MotionEstimator();
    MotionEstimate estimate(const RgbdCloud& before, const Hypothesis& h,
                            const std::vector<Eigen::Isometry3f>& initialGuesses) const;
    Verification verify(const RgbdCloud& before, const Hypothesis& h, const ChangeResult& change,
                        const std::vector<Eigen::Isometry3f>& initialGuesses) const;

  private:
    const RgbdCloud& after_;
    MotionParams params_;
    std::unique_ptr<PointGrid> grid_;
};

}  // namespace smx::push_verifier
