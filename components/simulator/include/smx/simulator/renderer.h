// Renders an organized RGB-D cloud of the world's shapes from a pinhole camera by ray casting,
// analytically against the primitives (plain data, no Bullet, no DDS), with Kinect-like noise.
#pragma once

#include <smx/simulator/world.h>

#include <cstdint>
#include <vector>

namespace smx::simulator {

struct Camera
{
    int width = 640;
    int height = 480;
    double fx = 525, fy = 525, cx = 319.5, cy = 239.5; // px, Kinect-like
    // Camera pose in the world; camera frame: x right, y down, z along the optical axis.
    Eigen::Isometry3d pose = lookAt(Eigen::Vector3d(0, -0.7, 0.7), Eigen::Vector3d(0, 0, 0));

    // A camera at `eye` looking at `target`, image up as close to world +z as possible.
    static Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);
};

// The head camera's ego-motion during arm motion ("a little", as a robot's head moves while the arm
// does): a smooth rotation about the camera's y (pan) and x (tilt) axes and a translation in its
// image plane, sinusoids of the simulated time t:
//   pan  = A·sin(2π f t),   tilt = 0.6·A·sin(2π·0.7 f t + 1),
//   x    = M·sin(2π f t + 0.5),  y = 0.5·M·sin(2π·0.9 f t),
// applied in the camera frame: pose(t) = base · [R_y(pan)·R_x(tilt), (x, y, 0)].
struct EgoMotion
{
    double amplitudeDeg = 1.0; // A
    double amplitudeMm = 5.0;  // M
    double frequencyHz = 0.5;  // f
    Eigen::Isometry3d pose(const Eigen::Isometry3d& base, double t) const;
};

// The sensor model. Missing pixels (grazing angle, out of range) always; noise and quantization when enabled.
struct NoiseOptions
{
    bool enabled = true; // depth noise and disparity quantization
    uint64_t seed = 0;
    double maxIncidenceDeg = 80; // pixels where ray and surface normal are further apart are missing (NaN)
    // Depth quantization by disparity steps: z = fx·baseline / d with d in 1/subpixel px steps.
    double baseline = 0.075;               // m
    double subpixel = 8;                   // disparity steps per pixel
    double minDepth = 0.4, maxDepth = 4.0; // m, outside: missing
    // Colour: shape colour · (ambient + (1 − ambient)·max(0, n·l)), l a light from above (world frame).
    bool shading = true;
    double ambient = 0.6;
    Eigen::Vector3d light = Eigen::Vector3d(0.3, -0.5, 1.0).normalized();
};

// The main scenario's sensor: NoiseOptions' defaults (Kinect-like depth noise, shading), seeded.
inline NoiseOptions seededNoise(uint64_t seed)
{
    NoiseOptions n;
    n.seed = seed;
    return n;
}

// Plain arrays laid out as smx::msg::LabeledPointCloud (row-major, 3 floats / 3 bytes per point).
struct RenderedCloud
{
    uint32_t width = 0, height = 0;
    std::vector<float> xyz; // camera frame, m; NaN where nothing was seen
    std::vector<uint8_t> rgb;
    std::vector<uint32_t> labels; // object id, 0 for table and background
    size_t valid() const;
};

// A colour image (rgb8, row-major) with the label of what each pixel shows; no sensor model: every
// surface the ray hits has its colour, the background colour where nothing is hit.
struct RenderedImage
{
    uint32_t width = 0, height = 0;
    std::vector<uint8_t> rgb;
    std::vector<uint32_t> labels;
};

class Renderer
{
  public:
    Renderer(const Camera& camera = {}, const NoiseOptions& noise = {});
    const Camera& camera() const { return camera_; }
    const NoiseOptions& noise() const { return noise_; }
    void setNoise(const NoiseOptions& n) { noise_ = n; }
    void setPose(const Eigen::Isometry3d& pose) { camera_.pose = pose; }
    // Threads of the ray casting (rows interleaved); ≤ 0: one per core. The result does not depend on it.
    void setThreads(int threads);
    int threads() const { return threads_; }

    // Renders `shapes`; with noise on, frame k of a renderer uses seed·k: identical per seed and frame.
    RenderedCloud render(const std::vector<WorldShape>& shapes);
    RenderedCloud render(const World& world) { return render(world.shapes()); }
    // The colour image of the same ray casting (shading as in NoiseOptions; no noise, no missing pixels).
    RenderedImage renderImage(const std::vector<WorldShape>& shapes, const Color& background = {0, 0, 0}) const;

    // Kinect depth noise σ(z) (m) at depth z (m): Nguyen, Izadi, Lovell, "Modeling Kinect Sensor
    // Noise for Improved 3D Reconstruction and Tracking", 3DIMPVT 2012, eq. for axial noise
    // σ_z(z) = 0.0012 + 0.0019·(z − 0.4)² (surface angle term left out).
    static double axialSigma(double z) { return 0.0012 + 0.0019 * (z - 0.4) * (z - 0.4); }

  private:
    Camera camera_;
    NoiseOptions noise_;
    uint64_t frame_ = 0;
    int threads_ = 2;
};

} // namespace smx::simulator
