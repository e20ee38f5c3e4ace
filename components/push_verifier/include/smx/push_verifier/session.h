// One run of segmentation verification by pushing, on plain data (Schiebener et al., Fig. 2):
// choose a hypothesis, push, analyse the change, verify and extend, push again.
#pragma once

#include <smx/push_verifier/change_detection.h>
#include <smx/push_verifier/initial_poses.h>
#include <smx/push_verifier/motion.h>
#include <smx/push_verifier/push_planning.h>
#include <smx/perception/xmeans.h>

#include <optional>
#include <string>

namespace smx::push_verifier {

struct SessionParams
{
    int maxPushes = 3;            // section IV-B: "it usually takes two or three pushes"
    int maxAttempts = 5;          // pushes that moved nothing before giving up
    size_t minSegmentPoints = 300;
    SelectionParams selection;
    PushParams push;
    ChangeParams change;
    MotionParams motion;
    HistogramGuessParams histogram;
    perception::XMeansParams xmeans;
    bool estimateTable = true;    // take `up` and the push target from the table plane
};

// The table plane by RANSAC: unit normal toward the camera (`up`), and where the optical axis meets it.
struct TablePlane
{
    Eigen::Vector3f up{0.0f, -1.0f, 0.0f};
    Eigen::Vector3f centre{0.0f, 0.0f, 1.0f};
    size_t inliers = 0;
};
std::optional<TablePlane> estimateTablePlane(const RgbdCloud& cloud, uint32_t seed = 1, float tolerance = 0.01f);

// Segment labels (0 = none) to hypotheses, one per label with at least `minPoints` valid points.
std::vector<Hypothesis> hypothesesFromLabels(const RgbdCloud& cloud, const std::vector<uint32_t>& labels,
                                             size_t minPoints);

struct StepReport
{
    int push = 0;                  // pushes made so far
    bool moved = false;            // anything changed
    size_t changedPoints = 0;
    bool verified = false;
    const char* reason = "";       // when not verified
    uint32_t hypothesis = 0;       // the followed hypothesis
    size_t verifiedPoints = 0;
    size_t candidatePoints = 0;
    Eigen::Isometry3f motion = Eigen::Isometry3f::Identity();
};

class VerificationSession
{
  public:
    explicit VerificationSession(SessionParams p) : p_(std::move(p)) {}

    // The first cloud and its segmentation; returns the first push, or nullopt if no hypothesis is eligible.
    std::optional<PushPlan> start(RgbdCloud cloud, const std::vector<uint32_t>& labels);
    // The cloud after the last push. `next` receives the next push, if any.
    StepReport afterPush(RgbdCloud cloud, std::optional<PushPlan>& next);

    bool done() const { return done_; }
    int pushes() const { return pushes_; }
    int verifiedPushes() const { return verifiedPushes_; }
    const Hypothesis* tracked() const { return tracked_ ? &*tracked_ : nullptr; }  // in the latest cloud
    const std::vector<Hypothesis>& hypotheses() const { return hypotheses_; }
    const RgbdCloud& cloud() const { return cloud_; }
    const TablePlane& table() const { return table_; }
    const ChangeResult& lastChange() const { return change_; }  // of the last afterPush()

  private:
    std::optional<PushPlan> planNext();
    std::vector<Hypothesis> candidates(const ChangeResult& change) const;
    std::vector<Eigen::Isometry3f> pushGuesses() const;
    std::vector<Eigen::Isometry3f> histogramGuesses(const Hypothesis& h, const RgbdCloud& after,
                                                    const ChangeResult& change) const;

    SessionParams p_;
    RgbdCloud cloud_;
    TablePlane table_;
    std::vector<Hypothesis> hypotheses_;
    std::optional<Hypothesis> tracked_;
    std::optional<Hypothesis> pushed_;
    PushPlan lastPush_;
    ChangeResult change_;
    std::vector<uint32_t> tried_;
    int pushes_ = 0;
    int verifiedPushes_ = 0;
    int attempts_ = 0;
    bool done_ = false;
};

}  // namespace smx::push_verifier
