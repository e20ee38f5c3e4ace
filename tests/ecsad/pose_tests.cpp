// Section 6.2: the acceptance criterion, and the milk carton (../shared/data/pcl/milk_color.pcd, moved by a
// known pose) found in the Kinect scene it was cut from, by the edge variant with the shipped forest.
#include <smx/ecsad/pose.h>

#include <catch2/catch.hpp>
#include <pcl/common/centroid.h>
#include <pcl/common/transforms.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>

using namespace smx::ecsad;

TEST_CASE("pose: the acceptance criterion of 12 deg and 5 mm")
{
    Eigen::Matrix4f a = Eigen::Matrix4f::Identity(), b = a;
    b.topLeftCorner<3, 3>() = Eigen::AngleAxisf(11.0f * 3.14159265f / 180, Eigen::Vector3f::UnitX()).toRotationMatrix();
    b(0, 3) = 0.004f;
    CHECK(poseWithin(b, a));
    b(0, 3) = 0.006f;
    CHECK_FALSE(poseWithin(b, a));
    b(0, 3) = 0;
    b.topLeftCorner<3, 3>() = Eigen::AngleAxisf(13.0f * 3.14159265f / 180, Eigen::Vector3f::UnitX()).toRotationMatrix();
    CHECK_FALSE(poseWithin(b, a));
}

TEST_CASE("pose: the milk carton found in its Kinect scene by the edge variant")
{
    const std::string data = std::string(SMX_SOURCE_DIR) + "/../shared/data/pcl/";
    if (!std::filesystem::exists(data + "milk_color.pcd") || !std::filesystem::exists(data + "milk_cartoon_all_small_clorox.pcd")) {
        WARN("skipped: " << data << "milk_color.pcd or milk_cartoon_all_small_clorox.pcd not found (../shared/data absent)");
        return;
    }
    auto model = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    auto scene = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    REQUIRE(pcl::io::loadPCDFile(data + "milk_color.pcd", *model) == 0); // x y z rgba: the colour unused
    REQUIRE(pcl::io::loadPCDFile(data + "milk_cartoon_all_small_clorox.pcd", *scene) == 0);
    // The model was cut from the scene. Its frame at its centroid (the criterion's 5 mm are at the object):
    // c the centroid's translation; moved by m, the pose that puts it back is c m^-1.
    Eigen::Vector4f centroid;
    pcl::compute3DCentroid(*model, centroid);
    const Eigen::Isometry3f c(Eigen::Translation3f(centroid.head<3>()));
    pcl::transformPointCloud(*model, *model, c.inverse().matrix());
    const Eigen::Isometry3f m = Eigen::Translation3f(0.05f, -0.03f, 0.1f) * Eigen::AngleAxisf(0.6f, Eigen::Vector3f(1, 2, 3).normalized());
    auto moved = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    pcl::transformPointCloud(*model, *moved, m.matrix());
    EdgeForest forest;
    forest.load(std::string(SMX_SOURCE_DIR) + "/config/models/ecsad_edges.yml.gz");
    PoseParams p;
    const PoseResult r = estimatePose(moved, scene, p, &forest);
    const Eigen::Matrix4f truth = (c * m.inverse()).matrix();
    const Eigen::Matrix4f err = truth.inverse() * r.pose;
    const float angle = std::acos(std::clamp((err.topLeftCorner<3, 3>().trace() - 1) / 2, -1.0f, 1.0f)) * 57.2958f;
    const float offset = 1000 * err.topRightCorner<3, 1>().norm();
    INFO("error " << angle << " deg, " << offset << " mm (at the model's origin)");
    INFO("inliers " << r.inlier_fraction << ", features " << r.object_features << " / " << r.scene_features
                    << ", iterations " << r.iterations << ", " << r.seconds << " s");
    CHECK(r.converged);
    CHECK(r.inlier_fraction >= 0.15f);
    CHECK(poseWithin(r.pose, truth));
    CHECK(r.object_features < r.object_points / 4); // the sparse edges
    CHECK_THROWS_WITH(estimatePose(moved, scene, p, nullptr), Catch::Contains("needs a trained edge forest"));
}
