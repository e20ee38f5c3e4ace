#include "head_camera.h"

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <string>

namespace smx::simulator {

const ParamBindings<HeadCamera::Settings>& HeadCamera::bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind<int>("width", [](Settings& s) -> int& { return s.camera.width; })
            .unit("px")
            .range(1, 4096)
            .description("image width");
        b.bind<int>("height", [](Settings& s) -> int& { return s.camera.height; })
            .unit("px")
            .range(1, 4096)
            .description("image height");
        b.bind<double>("fx", [](Settings& s) -> double& { return s.camera.fx; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length x");
        b.bind<double>("fy", [](Settings& s) -> double& { return s.camera.fy; })
            .unit("px")
            .range(1, 1e5)
            .description("focal length y");
        b.bind<double>("cx", [](Settings& s) -> double& { return s.camera.cx; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point x");
        b.bind<double>("cy", [](Settings& s) -> double& { return s.camera.cy; })
            .unit("px")
            .range(-1e5, 1e5)
            .description("principal point y");
        b.bind("camera_position", &Settings::position).unit("m").description("camera position, world frame");
        b.bind("camera_look_at", &Settings::lookAt)
            .unit("m")
            .description("point the optical axis goes through, world frame");
        b.bind<bool>("noise", [](Settings& s) -> bool& {
             return s.noise.enabled;
         }).description("Kinect-like depth noise and disparity quantization");
        b.bind<bool>("shading", [](Settings& s) -> bool& {
             return s.noise.shading;
         }).description("shade colours by a light from above (off: the scene's flat colours)");
        b.bind("rate_hz", &Settings::rateHz)
            .unit("Hz")
            .range(0, 100)
            .description("republish the current frame at this rate (0: only on connect and after pushes)");
        b.bind<double>("ego_motion_deg", [](Settings& s) -> double& { return s.ego.amplitudeDeg; })
            .unit("deg")
            .range(0, 10)
            .description("head camera ego-motion: amplitude of pan (tilt 0.6 of it)");
        b.bind<double>("ego_motion_mm", [](Settings& s) -> double& { return s.ego.amplitudeMm; })
            .unit("mm")
            .range(0, 100)
            .description("head camera ego-motion: translation");
        b.bind<double>("ego_motion_hz", [](Settings& s) -> double& { return s.ego.frequencyHz; })
            .unit("Hz")
            .range(0, 10)
            .description("head camera ego-motion: frequency");
        b.bind("render_threads", &Settings::renderThreads)
            .range(0, 64)
            .description("ray casting threads (0: one per core)");
    });
}

void HeadCamera::describe(ManifestBuilder& m)
{
    m.output<msg::PointCloud>("cloud").description("organized RGB-D cloud, camera frame, metres");
    m.output<msg::LabeledPointCloud>("ground_truth")
        .description("the same cloud with object id per pixel (0: table, background)");
    m.output<msg::Image>("image").description(
        "head camera colour image (rgb8), per frame while a grasp or an object motion runs, and on connect");
}

namespace {

Camera posed(const HeadCamera::Settings& s)
{
    Camera cam = s.camera;
    cam.pose = Camera::lookAt(point(s.position, "camera_position"), point(s.lookAt, "camera_look_at"));
    return cam;
}

NoiseOptions seeded(NoiseOptions noise, uint64_t seed)
{
    noise.seed = seed;
    return noise;
}

} // namespace

HeadCamera::HeadCamera(PartHost& host, const World& world, const Settings& s, uint64_t seed)
    : host_(host), world_(world), ego_(s.ego), cloudOut_(host.output<msg::PointCloud>("cloud")),
      truthOut_(host.output<msg::LabeledPointCloud>("ground_truth")), imageOut_(host.output<msg::Image>("image")),
      cloudRenderer_(posed(s), seeded(s.noise, seed)), imageRenderer_(cloudRenderer_.camera(), cloudRenderer_.noise())
{
    cloudRenderer_.setThreads(s.renderThreads);
    imageRenderer_.setThreads(s.renderThreads);
    imageBase_ = cloudRenderer_.camera().pose;
    imageRenderer_.setPose(ego_.pose(imageBase_, world_.time()));
    // Topics are volatile: a reader that matches later gets the current frame once it is seen.
    host_.every(0.05, [this] { publishToNewReaders(); });
    if (s.rateHz > 0) host_.every(1.0 / s.rateHz, [this] { publishFrame(); });
}

void HeadCamera::publishToNewReaders()
{
    const int readers = cloudOut_.subscribers() + truthOut_.subscribers();
    if (readers > readers_) publishFrame();
    readers_ = readers;
    const int imageReaders = imageOut_.subscribers();
    if (imageReaders > imageReaders_ && hasImage()) imageOut_.publish(image_);
    imageReaders_ = imageReaders;
}

double HeadCamera::renderCloud()
{
    const auto t0 = std::chrono::steady_clock::now();
    frame_ = cloudRenderer_.render(world_); // moved, not copied
    // Stamped when rendered, before any copy: a consumer's now - stamp is the whole way from here.
    const int64_t stamp = msg::nowNs();
    const double ms = msSince(t0);
    host_.setMetric("render_ms", fmt::format("{:.1f}", ms));
    host_.setMetric("valid_points", std::to_string(frame_.valid()));
    if (!views_) fillMessages(stamp);
    publishFrame(stamp);
    return ms;
}

// The copying path ($SMX_CLOUD_VIEWS=off): the messages are filled once per rendered frame;
// republishing only stamps and sends them (the port copies them into its shared samples).
void HeadCamera::fillMessages(int64_t stamp)
{
    const size_t n = frame_.width * size_t{frame_.height};
    cloud_.header().frame_id("camera");
    cloud_.width(frame_.width);
    cloud_.height(frame_.height);
    cloud_.xyz() = frame_.xyz;
    cloud_.rgb() = frame_.rgb;
    countCloudCopy(cloudOut_.topic(), "simulator: render -> message", n, stamp);
    truth_.header().frame_id("camera");
    truth_.width(frame_.width);
    truth_.height(frame_.height);
    truth_.xyz() = frame_.xyz;
    truth_.rgb() = frame_.rgb;
    truth_.labels() = frame_.labels;
    countCloudCopy(truthOut_.topic(), "simulator: render -> message", n, stamp);
}

// The frame copied into a loaned sample of `out` (on the zero-copy path the writer's shared memory:
// the one copy between the renderer and a reader's view) and published.
template <class T> void HeadCamera::publishLoan(Output<T>& out, int64_t stamp, bool labels)
{
    CloudLoan loan = out.loan(frame_.width, frame_.height);
    const size_t n = loan.points();
    std::memcpy(loan.xyz(), frame_.xyz.data(), 3 * n * sizeof(float));
    std::memcpy(loan.rgb(), frame_.rgb.data(), 3 * n);
    if (labels) std::memcpy(loan.labels(), frame_.labels.data(), n * sizeof(uint32_t));
    countCloudCopy(out.topic(), "simulator: render -> loan", n, stamp);
    loan.frameId = "camera";
    loan.stampNs = stamp;
    if (!out.publish(loan)) host_.log().warn("could not publish the frame on {}", out.topic());
}

// `stamp` 0: now (a republished frame).
void HeadCamera::publishFrame(int64_t stamp)
{
    if (!hasCloud()) return;
    // One stamp for the cloud and its ground truth: consumers pair the two by it.
    if (stamp == 0) stamp = msg::nowNs();
    stamp_ = stamp;
    // Counted before: a reader matched while these go out is sent the frame again by the timer.
    readers_ = cloudOut_.subscribers() + truthOut_.subscribers();
    if (views_) {
        publishLoan(cloudOut_, stamp, false);
        publishLoan(truthOut_, stamp, true);
        return;
    }
    cloud_.header().stamp_ns(stamp);
    truth_.header().stamp_ns(stamp);
    cloudOut_.publish(cloud_);
    truthOut_.publish(truth_);
}

double HeadCamera::renderImage(int64_t& stamp)
{
    const auto t0 = std::chrono::steady_clock::now();
    imageRenderer_.setPose(ego_.pose(imageBase_, world_.time()));
    const RenderedImage img = imageRenderer_.renderImage(world_.shapes());
    const double ms = msSince(t0);
    // One stamp for the image, the hand poses and the object poses of a frame: consumers pair them by it.
    if (stamp == 0) stamp = msg::nowNs();
    image_.header().frame_id("camera");
    image_.header().stamp_ns(stamp);
    image_.width(img.width);
    image_.height(img.height);
    image_.encoding("rgb8");
    image_.step(3 * img.width);
    image_.data() = img.rgb;
    imageOut_.publish(image_);
    imageReaders_ = imageOut_.subscribers();
    host_.setMetric("image_ms", fmt::format("{:.1f}", ms));
    return ms;
}

} // namespace smx::simulator
