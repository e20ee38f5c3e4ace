// Choosing the hypothesis to push and planning the push (Schiebener et al., section III-B).
#pragma once

#include <smx/push_verifier/rgbd_cloud.h>

#include <optional>

namespace smx::push_verifier {

struct SelectionParams
{
    Eigen::Vector3f preferredPoint{0.0f, 0.0f, 0.8f};  // the workspace point in front of the robot (cloud frame)
    Eigen::Vector3f up{0.0f, -1.0f, 0.0f};             // against gravity, in the cloud frame
    size_t minPoints = 300;                            // "has at least a minimal size"
    float surroundRadius = 0.06f;                      // m; ring around the hypothesis that is its surroundings
    float minRelativeHeight = 0.01f;                   // m; "higher than its direct surroundings"
};

struct HypothesisInfo
{
    uint32_t id = 0;
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
    float top = 0;             // highest point along `up`
    float surroundings = 0;    // median height of the points around it
    float distance = 0;        // of the centroid to the preferred point
    bool eligible = false;
    const char* reason = "";   // why not, when not eligible
};

HypothesisInfo describeHypothesis(const RgbdCloud& cloud, const Hypothesis& h, const SelectionParams& p);

// Section III-B: the eligible hypothesis closest to the preferred point; nullopt when none is.
// `skip` lists hypothesis ids already tried without success.
std::optional<size_t> chooseHypothesis(const RgbdCloud& cloud, const std::vector<Hypothesis>& hypotheses,
                                       const SelectionParams& p, const std::vector<uint32_t>& skip = {});

struct PushParams
{
    Eigen::Vector3f pushTarget{0.0f, 0.0f, 0.8f};  // "a central point in front of the robot" (cloud frame)
    Eigen::Vector3f up{0.0f, -1.0f, 0.0f};
    float distance = 0.15f;    // m; section III-B: "values in the range of 10-20 cm turned out to work reliably"
    float approach = 0.03f;    // m; the pusher starts this far behind the object's back
    // The hand is "lowered besides the object" (III-B): the contact lies this high above the
    // hypothesis's lowest point, at most half its height, so that it hits the object's lower part
    // (a pusher at the centroid's height passes over the low step of a step-shaped object).
    float contactHeight = 0.03f; // m
    // The object's back is taken among the points within this lateral distance of the push line
    // through the centroid (all points when none is): for L and T shapes the centroid's line may
    // pass beside the object's parts that stick out backwards.
    float lateralBand = 0.02f;   // m
    float speed = 0.05f;       // m/s
    Eigen::Vector3f fallbackDirection{1.0f, 0.0f, 0.0f};  // when the object already sits at the target
};

struct PushPlan
{
    Eigen::Vector3f contact = Eigen::Vector3f::Zero();    // where the pusher starts
    Eigen::Vector3f direction = Eigen::Vector3f::Zero();  // unit, parallel to the table
    float distance = 0;
    float speed = 0;
};

// Pushes the hypothesis toward the target over a fixed distance, from its back side, low.
PushPlan planPush(const RgbdCloud& cloud, const Hypothesis& h, const PushParams& p);

}  // namespace smx::push_verifier
