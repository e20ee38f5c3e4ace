// smx_view (also `smx view`): the next message of a point cloud, labeled cloud or image topic as a
// PNG, so that users can look at what flows. Organized clouds are drawn pixel for pixel; unorganized
// ones are projected through a pinhole camera (Kinect-like intrinsics scaled to --width x --height,
// the cloud's own frame as the camera frame), nearest point first.
#include <smx/any_topic.h>
#include <smx/client.h>
#include <smx/evaluator/report.h>

#include <smx/msg/types.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>

namespace {

constexpr int kOk = 0, kFailure = 1, kBadInput = 2;

struct ViewOptions
{
    std::string topic;
    std::string out = "view.png";
    std::string what = "auto"; // auto, colour, labels, depth
    std::optional<int> domain;
    double wait = 5.0;
    uint32_t width = 640, height = 480; // unorganized clouds: the image they are projected into
    double follow = 0;                  // > 0: keep going, the newest message's picture every `follow` s
};

// A depth map (m, NaN where none) as an 8-bit colour image, near warm, far cold.
cv::Mat depthImage(const cv::Mat& depth)
{
    double lo = std::numeric_limits<double>::infinity(), hi = 0;
    for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
            const float z = depth.at<float>(v, u);
            if (std::isfinite(z)) lo = std::min(lo, double(z)), hi = std::max(hi, double(z));
        }
    cv::Mat grey(depth.size(), CV_8UC1, cv::Scalar(0)), mask(depth.size(), CV_8UC1, cv::Scalar(0));
    for (int v = 0; v < depth.rows; ++v)
        for (int u = 0; u < depth.cols; ++u) {
            const float z = depth.at<float>(v, u);
            if (!std::isfinite(z)) continue;
            grey.at<uint8_t>(v, u) = uint8_t(255.0 - 254.0 * (hi > lo ? (z - lo) / (hi - lo) : 0.0));
            mask.at<uint8_t>(v, u) = 255;
        }
    cv::Mat colour;
    cv::applyColorMap(grey, colour, cv::COLORMAP_JET);
    cv::Mat out(depth.size(), CV_8UC3, cv::Scalar(0, 0, 0));
    colour.copyTo(out, mask);
    return out;
}

// Points as (x, y, z) floats, optional rgb and labels, into a picture of `what`.
cv::Mat drawCloud(uint32_t width, uint32_t height, const std::vector<float>& xyz, const std::vector<uint8_t>& rgb,
                  const std::vector<uint32_t>* labels, const std::string& what, const ViewOptions& o)
{
    const size_t n = xyz.size() / 3;
    const bool organized = height > 1 && size_t(width) * height == n;
    const uint32_t W = organized ? width : o.width, H = organized ? height : o.height;
    cv::Mat depth(int(H), int(W), CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
    std::vector<uint8_t> outRgb(size_t(W) * H * 3, 0);
    std::vector<uint32_t> outLabels(size_t(W) * H, 0);
    const double f = 525.0 * W / 640.0, cx = (W - 1) / 2.0, cy = (H - 1) / 2.0;
    for (size_t i = 0; i < n; ++i) {
        const float x = xyz[3 * i], y = xyz[3 * i + 1], z = xyz[3 * i + 2];
        if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) continue;
        size_t p = i;
        if (!organized) {
            if (!(z > 0)) continue;
            const long u = std::lround(f * x / z + cx), v = std::lround(f * y / z + cy);
            if (u < 0 || v < 0 || u >= long(W) || v >= long(H)) continue;
            p = size_t(v) * W + size_t(u);
            const float seen = depth.at<float>(int(v), int(u));
            if (std::isfinite(seen) && seen <= z) continue; // nearest point first
        }
        depth.at<float>(int(p / W), int(p % W)) = z;
        if (rgb.size() == 3 * n)
            for (int k = 0; k < 3; ++k) outRgb[3 * p + k] = rgb[3 * i + k];
        if (labels && labels->size() == n) outLabels[p] = (*labels)[i];
    }
    if (what == "labels") return smx::evaluator::labelImage(W, H, outLabels);
    if (what == "depth" || rgb.size() != 3 * n) return depthImage(depth);
    return smx::evaluator::colourImage(W, H, outRgb);
}

cv::Mat drawImage(const smx::msg::Image& m)
{
    const int w = int(m.width()), h = int(m.height());
    const std::string& e = m.encoding();
    auto need = [&](size_t bytesPerPixel) {
        if (m.step() < m.width() * bytesPerPixel || m.data().size() < size_t(m.step()) * m.height())
            throw std::invalid_argument(fmt::format("image {}x{} {} with step {} has {} bytes of data", w, h, e,
                                                    m.step(), m.data().size()));
    };
    void* data = const_cast<uint8_t*>(m.data().data());
    if (e == "rgb8" || e == "bgr8") {
        need(3);
        cv::Mat img(h, w, CV_8UC3, data, m.step());
        cv::Mat out;
        if (e == "rgb8")
            cv::cvtColor(img, out, cv::COLOR_RGB2BGR);
        else
            out = img.clone();
        return out;
    }
    if (e == "mono8") {
        need(1);
        return cv::Mat(h, w, CV_8UC1, data, m.step()).clone();
    }
    if (e == "mono16" || e == "32FC1") {
        need(e == "mono16" ? 2 : 4);
        cv::Mat img(h, w, e == "mono16" ? CV_16UC1 : CV_32FC1, data, m.step());
        cv::Mat depth;
        img.convertTo(depth, CV_32FC1, e == "mono16" ? 0.001 : 1.0);
        if (e == "mono16") depth.setTo(std::numeric_limits<float>::quiet_NaN(), img == 0);
        return depthImage(depth);
    }
    throw std::invalid_argument("image encoding '" + e + "' is not one of rgb8, bgr8, mono8, mono16, 32FC1");
}

int view(const ViewOptions& o)
{
    using namespace smx;
    const int domain = smx::dds::resolveDomain(o.domain, std::nullopt);
    Client client(domain, ClientOptions::withDiscovery());
    Discovery& discovery = client.discovery();
    const auto typeName = discovery.writerType(o.topic, std::chrono::milliseconds(int(o.wait * 1000)));
    if (!typeName) {
        std::cerr << fmt::format("smx view: no publisher of '{}' on domain {} within {:.1f} s\n", o.topic, domain, o.wait);
        return kFailure;
    }
    const msg::MessageType* type = msg::findType(*typeName);
    const bool cloud = type == &msg::typeOf<msg::PointCloud>(), labeled = type == &msg::typeOf<msg::LabeledPointCloud>(),
               image = type == &msg::typeOf<msg::Image>();
    if (!type || !(cloud || labeled || image)) {
        std::cerr << fmt::format("smx view: '{}' carries {}; smx view draws PointCloud, LabeledPointCloud and Image\n",
                                 o.topic, *typeName);
        return kBadInput;
    }
    std::mutex m;
    std::condition_variable cv;
    cv::Mat picture;
    std::string error, summary;
    bool done = false;
    auto lastPicture = std::chrono::steady_clock::time_point{};
    AnyReader reader(client, o.topic, *type, [&](const void* sample) {
        std::lock_guard<std::mutex> lock(m);
        if (done) return;
        if (o.follow > 0) {
            // The newest message once per period, replacing the file whole (written aside, renamed).
            const auto now = std::chrono::steady_clock::now();
            if (now - lastPicture < std::chrono::duration<double>(o.follow)) return;
            lastPicture = now;
        }
        try {
            if (image) {
                picture = drawImage(*static_cast<const msg::Image*>(sample));
            } else if (labeled) {
                const auto& c = *static_cast<const msg::LabeledPointCloud*>(sample);
                picture = drawCloud(c.width(), c.height(), c.xyz(), c.rgb(), &c.labels(),
                                    o.what == "auto" ? "labels" : o.what, o);
            } else {
                const auto& c = *static_cast<const msg::PointCloud*>(sample);
                picture = drawCloud(c.width(), c.height(), c.xyz(), c.rgb(), nullptr, o.what == "auto" ? "colour" : o.what, o);
            }
            summary = type->summary(sample, false);
        } catch (const std::exception& e) {
            error = e.what();
        }
        if (o.follow > 0 && error.empty()) {
            const std::string aside = o.out + ".tmp.png";
            if (cv::imwrite(aside, picture) && std::rename(aside.c_str(), o.out.c_str()) == 0) return;
            error = "cannot write " + o.out;
        }
        done = true;
        cv.notify_all();
    });
    if (o.follow > 0) {
        // Until stopped (SIGTERM, SIGINT) or a message cannot be drawn.
        std::unique_lock<std::mutex> lock(m);
        cv.wait(lock, [&] { return done; });
        std::cerr << fmt::format("smx view: {}: {}\n", o.topic, error);
        return kFailure;
    }
    std::unique_lock<std::mutex> lock(m);
    if (!cv.wait_for(lock, std::chrono::milliseconds(int(o.wait * 1000)), [&] { return done; })) {
        std::cerr << fmt::format("smx view: no message on '{}' within {:.1f} s\n", o.topic, o.wait);
        return kFailure;
    }
    if (!error.empty()) {
        std::cerr << fmt::format("smx view: {}: {}\n", o.topic, error);
        return kFailure;
    }
    if (!cv::imwrite(o.out, picture)) {
        std::cerr << fmt::format("smx view: cannot write {}\n", o.out);
        return kFailure;
    }
    std::cout << fmt::format("{}: {}x{} picture of {} in {}\n", o.topic, picture.cols, picture.rows, summary, o.out);
    return kOk;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"smx view: the next message of a point cloud, labeled cloud or image topic as a PNG"};
    app.name("smx view");
    ViewOptions o;
    app.add_option("topic", o.topic, "topic name")->required();
    app.add_option("-o,--out", o.out, "PNG file to write")->capture_default_str();
    app.add_option("--what", o.what, "auto (clouds: colours, labeled clouds: labels), colour, labels or depth")
        ->check(CLI::IsMember({"auto", "colour", "labels", "depth"}))
        ->capture_default_str();
    app.add_option("--domain", o.domain, "DDS domain id (default: $SMX_DOMAIN, then 0)");
    app.add_option("--wait", o.wait, "seconds to wait for a publisher and a message")->default_val(5.0);
    app.add_option("--width", o.width, "unorganized clouds: picture width")->default_val(640)->check(CLI::Range(16, 8192));
    app.add_option("--height", o.height, "unorganized clouds: picture height")->default_val(480)->check(CLI::Range(16, 8192));
    app.add_option("--follow", o.follow,
                   "keep following the topic: the newest message's picture into --out every this many seconds, until stopped")
        ->check(CLI::Range(0.05, 3600.0));
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? kOk : kBadInput;
    }
    try {
        return view(o);
    } catch (const std::exception& e) {
        std::cerr << "smx view: error: " << e.what() << "\n";
        return kFailure;
    }
}
