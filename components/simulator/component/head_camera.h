// The TabletopSimulator's head camera: the organized RGB-D cloud and its ground truth from a still
// camera (on `cloud` and `ground_truth`, filled in loaned samples), and the colour images of the same
// camera with ego-motion (on `image`), both rendered from the World.
#pragma once

#include "simulator_part.h"

#include <smx/msg/types.h>
#include <smx/simulator/renderer.h>
#include <smx/simulator/world.h>

#include <cstdint>
#include <vector>

namespace smx::simulator {

class HeadCamera
{
  public:
    // The camera, the sensor model and the ego-motion of smx_simulator (their defaults in renderer.h).
    struct Settings
    {
        Camera camera;                              // image size and intrinsics (its pose: the two below)
        std::vector<double> position{0, -0.7, 0.7}; // m, world frame
        std::vector<double> lookAt{0, 0, 0};        // m, world frame
        NoiseOptions noise;                         // noise and shading on or off (its seed: the table top's)
        double rateHz = 0;                          // republishing the frame (0: on connect and after pushes)
        EgoMotion ego;                              // of the images' camera
        int renderThreads = 2;                      // 0: one per core
    };
    static const ParamBindings<Settings>& bindings();
    static void describe(ManifestBuilder& m); // its ports: cloud, ground_truth, image

    // `seed`: of the depth noise.
    HeadCamera(PartHost& host, const World& world, const Settings& s, uint64_t seed);

    // The clouds' camera pose in the world (still): the camera frame of a push.
    const Eigen::Isometry3d& cloudPose() const { return cloudRenderer_.camera().pose; }
    // The images' camera pose in the world at the last image (ego-motion): the camera frame of a grasp and
    // of the hand and object poses.
    const Eigen::Isometry3d& imagePose() const { return imageRenderer_.camera().pose; }

    bool hasCloud() const { return !frame_.xyz.empty(); }
    bool hasImage() const { return !image_.data().empty(); }
    // Renders the cloud and its ground truth and publishes both; returns the render time, ms.
    double renderCloud();
    // The stamp of the cloud published last.
    int64_t cloudStamp() const { return stamp_; }
    // Renders the image at the ego-motion pose of the World's time and publishes it stamped `stamp`
    // (0: now, and `stamp` set to it); returns the render time, ms.
    double renderImage(int64_t& stamp);

  private:
    void fillMessages(int64_t stamp);
    template <class T> void publishLoan(Output<T>& out, int64_t stamp, bool labels);
    void publishFrame(int64_t stamp = 0);
    void publishToNewReaders();

    PartHost& host_;
    const World& world_;
    EgoMotion ego_;
    Output<msg::PointCloud> cloudOut_;
    Output<msg::LabeledPointCloud> truthOut_;
    Output<msg::Image> imageOut_;
    Renderer cloudRenderer_;
    Renderer imageRenderer_;                                      // the cloud camera's, with ego-motion
    Eigen::Isometry3d imageBase_ = Eigen::Isometry3d::Identity(); // its pose without ego-motion
    RenderedCloud frame_;
    bool views_ = cloudViewsOn(); // frames sent from loans ($SMX_CLOUD_VIEWS), else from the messages below
    int64_t stamp_ = 0;           // of the frame published last
    msg::PointCloud cloud_;
    msg::LabeledPointCloud truth_;
    int readers_ = 0; // matched readers of cloud + ground_truth when last published
    msg::Image image_;
    int imageReaders_ = 0;
};

} // namespace smx::simulator
