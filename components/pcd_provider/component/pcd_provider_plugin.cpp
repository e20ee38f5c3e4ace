// PcdProvider: publishes PCD files (one file, or a folder / glob as a sorted sequence), or the
// colour/depth pairs of a TUM-RGB-D-style folder, at a rate, with the files' ground-truth labels (a
// `label` field, as mOSD's) on a second topic.
#include <smx/component.h>

#include <smx/perception/pcl.h>
#include <smx/msg/types.h>
#include <smx/pcd_provider/pcd_files.h>
#include <smx/pcd_provider/rgbd_folder.h>

#include <filesystem>
#include <optional>

namespace smx::pcd_provider {

namespace {

// What the component's properties set (besides the required `path`): the plugin's own, and the
// association of TUM-RGB-D folders (rgbd_folder.h).
struct Settings
{
    double rate_hz = 1.0;
    bool loop = true;
    std::string frame_id = "camera";
    bool frame_id_from_file = false;
    int64_t wait_for_subscribers = 0;
    int64_t wait_for_ground_truth_subscribers = 0;
    double match_settle_s = 0.5;
    double rgbd_max_difference = kRgbdMaxDifference;
    double pace_timeout_s = 30.0;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("rate_hz", &Settings::rate_hz)
            .unit("Hz")
            .range(0.001, 1000)
            .description("files published per second (at most)");
        b.bind("loop", &Settings::loop)
            .description("start again after the last file (false: each file once, then done)");
        b.bind("frame_id", &Settings::frame_id).description("header.frame_id of the published clouds");
        b.bind("frame_id_from_file", &Settings::frame_id_from_file)
            .description("header.frame_id is the file's name (e.g. learn12.pcd), for evaluations per file");
        b.bind("wait_for_subscribers", &Settings::wait_for_subscribers)
            .range(0, 1000)
            .description("publish only once `cloud` has this many readers");
        b.bind("wait_for_ground_truth_subscribers", &Settings::wait_for_ground_truth_subscribers)
            .range(0, 1000)
            .description("and `ground_truth` this many (e.g. the evaluator's)");
        b.bind("match_settle_s", &Settings::match_settle_s)
            .unit("s")
            .range(0, 60)
            .description("with wait_for_*: start this long after the readers have matched (Fast DDS matches the "
                         "two ends of a pair one after the other; what is written in between is lost to the reader)");
        b.bind("rgbd_max_difference", &Settings::rgbd_max_difference)
            .unit("s")
            .range(1e-6, 10)
            .description("TUM-RGB-D folders: colour and depth frames further apart in time are not paired");
        b.bind("pace_timeout_s", &Settings::pace_timeout_s)
            .unit("s")
            .range(0.1, 3600)
            .description("with `pace` matched: publish the next file anyway after this long (logged)");
    });
}

} // namespace

class PcdProvider : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Publishes PCD files (XYZ / XYZRGB / XYZRGBA, organized or not) as PointCloud messages, "
                      "and their `label` field (a data set's ground truth) as LabeledPointCloud");
        m.output<msg::PointCloud>("cloud").description("one cloud per file, in sorted path order");
        m.output<msg::LabeledPointCloud>("ground_truth")
            .description("the file's `label` field with its points, stamped as its cloud (files without one: nothing)");
        m.input<msg::LabeledPointCloud>("pace")
            .optional()
            .description("while a writer is matched here (e.g. wired to the segmenter's labels): the next file "
                         "goes out once a message stamped as the last cloud came back, or pace_timeout_s passed");
        m.required<std::string>("path").description(
            "a .pcd file, a folder of them, a glob (e.g. data/*.pcd), or a TUM-RGB-D-style folder (rgb.txt and "
            "depth.txt, or rgb/ and depth/; camera.txt for the intrinsics)");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::PointCloud>("cloud"));
        truthOut_.emplace(output<msg::LabeledPointCloud>("ground_truth"));
        applyProperties(bindings(), settings_);
        const std::string path = property<std::string>("path");
        if (isRgbdFolder(path)) {
            for (const RgbdFrame& f : listRgbdFolder(path, settings_.rgbd_max_difference)) {
                files_.push_back(f.depth_path);
                rgbd_.push_back(f);
            }
            intrinsics_ = readRgbdIntrinsics(path);
        } else {
            files_ = listPcdFiles(path);
        }
        load(0); // a missing or malformed first file fails at init, naming the file
        if (rgbd_.empty())
            log().info("{} PCD file(s), first {} ({} x {}{})", files_.size(), files_.front(), msg_.width(),
                       msg_.height(), hasTruth_ ? ", with labels" : "");
        else
            log().info("{} colour/depth pair(s) in {}, first {} ({} x {}; fx {}, fy {}, cx {}, cy {}, depth scale {})",
                       rgbd_.size(), path, rgbd_.front().name, msg_.width(), msg_.height(), intrinsics_.fx,
                       intrinsics_.fy, intrinsics_.cx, intrinsics_.cy, intrinsics_.depth_scale);
        pace_.emplace(input<msg::LabeledPointCloud>("pace"));
        pace_->onMessage([this](const msg::LabeledPointCloud& m) {
            if (waiting_ && m.header().stamp_ns() == sentStamp_) waiting_ = false;
        });
        timer_ = every(1.0 / settings_.rate_hz, [this] { tick(); });
    }

  private:
    void load(size_t i)
    {
        if (!rgbd_.empty()) {
            loadRgbdFrame(rgbd_[i], intrinsics_, rgbdCloud_);
            msg_.width(rgbdCloud_.width);
            msg_.height(rgbdCloud_.height);
            msg_.xyz(rgbdCloud_.xyz);
            msg_.rgb(rgbdCloud_.rgb);
            hasTruth_ = false;
        } else {
            hasTruth_ = loadPcd(files_[i], cloud_, &labels_);
            perception::fromPcl(cloud_, msg_);
        }
        const std::string frame = !settings_.frame_id_from_file ? settings_.frame_id
                                  : rgbd_.empty()               ? std::filesystem::path(files_[i]).filename().string()
                                                                : rgbd_[i].name;
        msg_.header().frame_id(frame);
        if (hasTruth_) {
            perception::fromPcl(cloud_, labels_, truth_);
            truth_.header().frame_id(frame);
        }
        loaded_ = i;
    }

    void tick()
    {
        if (done_) return;
        const int64_t waitFor = settings_.wait_for_subscribers,
                      waitForTruth = settings_.wait_for_ground_truth_subscribers;
        if (out_->subscribers() < waitFor || truthOut_->subscribers() < waitForTruth) {
            matchedAt_ = 0;
            return;
        }
        if ((waitFor > 0 || waitForTruth > 0) && published_ == 0) {
            if (matchedAt_ == 0) matchedAt_ = msg::nowNs();
            if ((msg::nowNs() - matchedAt_) * 1e-9 < settings_.match_settle_s) return;
        }
        if (waiting_) {
            if ((msg::nowNs() - sentStamp_) * 1e-9 < settings_.pace_timeout_s) return;
            log().warn("pace: nothing stamped as {} came back in {:.1f} s; publishing the next file",
                       files_[sent_], settings_.pace_timeout_s);
            waiting_ = false;
        }
        if (loaded_ != next_) load(next_);
        // One stamp for a file's cloud and its ground truth: consumers pair them by it.
        const int64_t stamp = msg::nowNs();
        msg_.header().stamp_ns(stamp);
        out_->publish(msg_);
        if (hasTruth_) {
            truth_.header().stamp_ns(stamp);
            truthOut_->publish(truth_);
        }
        sentStamp_ = stamp;
        sent_ = next_;
        waiting_ = pace_->publishers() > 0;
        setMetric("published", std::to_string(++published_));
        setMetric("file", files_[next_]);
        if (++next_ == files_.size()) {
            next_ = 0;
            if (!settings_.loop) {
                done_ = true;
                cancel(timer_);
                log().info("published all {} file(s); not looping", files_.size());
                setDone();
            }
        }
    }

    std::optional<Output<msg::PointCloud>> out_;
    std::optional<Output<msg::LabeledPointCloud>> truthOut_;
    std::optional<Input<msg::LabeledPointCloud>> pace_;
    std::vector<std::string> files_;  // PCD files, or the depth images of rgbd_
    std::vector<RgbdFrame> rgbd_;     // a TUM-RGB-D-style folder's pairs (empty: PCD files)
    RgbdIntrinsics intrinsics_;
    RgbdCloud rgbdCloud_;
    pcl::PointCloud<pcl::PointXYZRGBA> cloud_;
    std::vector<uint32_t> labels_;
    msg::PointCloud msg_;
    msg::LabeledPointCloud truth_;
    Settings settings_;
    size_t loaded_ = SIZE_MAX, next_ = 0, sent_ = 0;
    uint64_t published_ = 0;
    int64_t sentStamp_ = 0;
    int64_t matchedAt_ = 0;
    bool done_ = false, hasTruth_ = false, waiting_ = false;
    TimerId timer_{};
};

} // namespace smx::pcd_provider

SMX_REGISTER_COMPONENT(smx::pcd_provider::PcdProvider, "PcdProvider")
