// One object from several views (Mustafa et al., section III-A, Fig. 2): per view the table removed by a
// RANSAC plane and the object cut out by Euclidean clustering (PCL), its colours calibrated by the view's
// checker, its textlets; the views merged by the cameras' poses; the signature. Every view reports its
// state, so that a missing view, an empty cluster or an unseen checker is told, not fatal.
#pragma once

#include <smx/multiview/relations.h>

#include <optional>
#include <string>
#include <vector>

namespace smx::multiview {

struct ViewInput
{
    std::vector<ColoredPoint> points;                              // the whole view, camera frame
    Eigen::Isometry3f camera_pose = Eigen::Isometry3f::Identity(); // camera -> world (the table top z = 0)
    std::optional<CheckerPatches> checker;                         // the checker's patches, if found
};

enum class ViewState { Ok, Missing, NoObject, NoChecker };
const char* viewStateName(ViewState s);

struct ViewReport
{
    ViewState state = ViewState::Ok;
    std::string message;     // what is wrong, for the log
    size_t points = 0;       // in the view
    size_t object_points = 0; // in the object's cluster
    size_t textlets = 0;
    float calibration_residual = -1; // -1: not calibrated
};

struct RecognitionParams
{
    float plane_distance = 0.008f;   // m: the table's RANSAC plane; points below or within go
    float cluster_tolerance = 0.01f; // m: Euclidean clustering
    int min_cluster_points = 150;
    float workspace_radius = 0.2f;   // m: the object's cluster is the one nearest the workspace centre
    Eigen::Vector3f workspace_centre = Eigen::Vector3f::Zero(); // world frame
    bool calibrate = true;           // section III-C, with each view's checker
    TextletParams textlets;
    HistogramParams histograms;
};

struct Description
{
    std::vector<Textlet> textlets; // merged, world frame
    Signature signature;
    std::vector<ViewReport> views;
    bool ok = false;               // two textlets or more from the views
    std::string error;             // when not ok
    Eigen::Vector3f centroid = Eigen::Vector3f::Zero(); // of the merged object points, world frame
};

// One view's part: the object's cluster, its colours calibrated (when `calibrate` and a checker), its
// textlets in the world frame; the report tells what happened. Never throws for bad data.
struct ViewTextlets
{
    std::vector<Textlet> textlets; // world frame
    ViewReport report;
    Eigen::Vector3f point_sum = Eigen::Vector3f::Zero(); // of the cluster's points, world frame
};
ViewTextlets describeView(const ViewInput& view, size_t index, const RecognitionParams& params = {});

// The views' textlets merged and the signature (two textlets or more; else ok false with the reason).
Description mergeViews(const std::vector<ViewTextlets>& views, const RecognitionParams& params = {});

// describeView for each, then mergeViews. Never throws for bad data: a view without points is Missing, one without a cluster NoObject, one
// without a checker (with calibrate on) NoChecker (its colours then used as seen); no textlets at all:
// ok false with the reason.
Description describeObject(const std::vector<ViewInput>& views, const RecognitionParams& params = {});

} // namespace smx::multiview
