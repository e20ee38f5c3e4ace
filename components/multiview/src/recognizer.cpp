#include <smx/multiview/recognizer.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/PointIndices.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <stdexcept>

namespace smx::multiview {

namespace {

// The object's points of one view (camera frame), or empty with the reason.
std::vector<ColoredPoint> objectCluster(const ViewInput& v, const RecognitionParams& p, std::string& why)
{
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (const ColoredPoint& q : v.points)
        cloud->push_back({q.position.x(), q.position.y(), q.position.z()});
    // Section III-A: "table removal is applied using a RANSAC-based plane detection".
    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(p.plane_distance);
    sac.setMaxIterations(200);
    sac.setOptimizeCoefficients(true);
    sac.setInputCloud(cloud);
    pcl::PointIndices on;
    pcl::ModelCoefficients plane;
    sac.segment(on, plane);
    if (plane.values.size() != 4) {
        why = "no table plane found";
        return {};
    }
    Eigen::Vector4f h(plane.values[0], plane.values[1], plane.values[2], plane.values[3]);
    if (h[3] < 0) h = -h; // positive on the camera's side (the camera at the origin)
    auto above = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    std::vector<size_t> from;
    for (size_t i = 0; i < cloud->size(); ++i)
        if (h.head<3>().dot((*cloud)[i].getVector3fMap()) + h[3] > p.plane_distance) {
            above->push_back((*cloud)[i]);
            from.push_back(i);
        }
    if (above->size() < static_cast<size_t>(p.min_cluster_points)) {
        why = std::to_string(above->size()) + " points above the table";
        return {};
    }
    // "the segmentation is performed using 3D Euclidean clustering".
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
    ec.setClusterTolerance(p.cluster_tolerance);
    ec.setMinClusterSize(p.min_cluster_points);
    ec.setMaxClusterSize(static_cast<int>(above->size()));
    ec.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    ec.setInputCloud(above);
    std::vector<pcl::PointIndices> clusters;
    ec.extract(clusters);
    const pcl::PointIndices* best = nullptr;
    float best_d = p.workspace_radius;
    for (const auto& c : clusters) {
        Eigen::Vector3f centroid = Eigen::Vector3f::Zero();
        for (int i : c.indices)
            centroid += (*above)[static_cast<size_t>(i)].getVector3fMap();
        centroid = v.camera_pose * Eigen::Vector3f(centroid / static_cast<float>(c.indices.size()));
        const float d = (centroid - p.workspace_centre).head<2>().norm();
        if (d < best_d) best_d = d, best = &c;
    }
    if (!best) {
        why = std::to_string(clusters.size()) + " clusters above the table, none within " +
              std::to_string(p.workspace_radius) + " m of the workspace centre";
        return {};
    }
    std::vector<ColoredPoint> out;
    for (int i : best->indices)
        out.push_back(v.points[from[static_cast<size_t>(i)]]);
    return out;
}

} // namespace

const char* viewStateName(ViewState s)
{
    switch (s) {
    case ViewState::Ok: return "ok";
    case ViewState::Missing: return "missing";
    case ViewState::NoObject: return "no object";
    case ViewState::NoChecker: return "no checker";
    }
    return "?";
}

ViewTextlets describeView(const ViewInput& v, size_t k, const RecognitionParams& p)
{
    ViewTextlets out;
    ViewReport& r = out.report;
    r.points = v.points.size();
    if (v.points.empty()) {
        r.state = ViewState::Missing;
        r.message = "view " + std::to_string(k) + ": no points (camera missing)";
        return out;
    }
    std::string why;
    std::vector<ColoredPoint> object = objectCluster(v, p, why);
    r.object_points = object.size();
    if (object.empty()) {
        r.state = ViewState::NoObject;
        r.message = "view " + std::to_string(k) + ": no object (" + why + ")";
        return out;
    }
    if (p.calibrate) {
        try {
            if (!v.checker) throw std::invalid_argument("colour checker not found in the view");
            const ColorCalibration c = calibrate(*v.checker); // section III-C
            for (ColoredPoint& q : object)
                q.color = c.apply(q.color);
            r.calibration_residual = c.residual;
        } catch (const std::invalid_argument& e) {
            r.state = ViewState::NoChecker;
            r.message = "view " + std::to_string(k) + ": " + e.what() + "; its colours used uncalibrated";
        }
    }
    out.textlets = transformed(extractTextlets(object, Eigen::Vector3f::Zero(), p.textlets), v.camera_pose);
    r.textlets = out.textlets.size();
    for (const ColoredPoint& q : object)
        out.point_sum += v.camera_pose * q.position;
    return out;
}

Description mergeViews(const std::vector<ViewTextlets>& views, const RecognitionParams& p)
{
    Description d;
    size_t points = 0;
    for (const ViewTextlets& v : views) {
        d.textlets.insert(d.textlets.end(), v.textlets.begin(), v.textlets.end()); // section III-A: "combined in the 3D space"
        d.views.push_back(v.report);
        d.centroid += v.point_sum;
        points += v.report.object_points;
    }
    if (points > 0) d.centroid /= static_cast<float>(points);
    if (d.textlets.size() < 2) {
        d.error = std::to_string(d.textlets.size()) + " textlets from " + std::to_string(views.size()) + " views";
        for (const ViewReport& r : d.views)
            if (!r.message.empty()) d.error += "; " + r.message;
        return d;
    }
    d.signature = signature(d.textlets, p.histograms);
    d.ok = true;
    return d;
}

Description describeObject(const std::vector<ViewInput>& views, const RecognitionParams& p)
{
    std::vector<ViewTextlets> parts;
    for (size_t k = 0; k < views.size(); ++k)
        parts.push_back(describeView(views[k], k, p));
    return mergeViews(parts, p);
}

} // namespace smx::multiview
