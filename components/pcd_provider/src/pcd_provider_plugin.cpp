// PcdProvider: publishes PCD files (one file, or a folder / glob as a sorted sequence) at a rate.
#include <smx/component.h>

#include <smx/convert/pcl.h>
#include <smx/msg/types.h>
#include <smx/pcd_provider/pcd_files.h>

#include <optional>

namespace smx::pcd {

class PcdProvider : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Publishes PCD files (XYZ / XYZRGB / XYZRGBA, organized or not) as PointCloud messages");
        m.output<msg::PointCloud>("cloud").description("one cloud per file, in sorted path order");
        m.required<std::string>("path").description("a .pcd file, a folder of them, or a glob (e.g. data/*.pcd)");
        m.property("rate_hz", 1.0).unit("Hz").range(0.001, 1000).description("files published per second");
        m.property("loop", true).description("start again after the last file (false: publish each file once)");
        m.property("frame_id", "camera").description("header.frame_id of the published clouds");
        m.property("wait_for_subscribers", 0)
            .range(0, 1000)
            .description("publish only once `cloud` has this many readers");
    }

    void onInit() override
    {
        out_.emplace(output<msg::PointCloud>("cloud"));
        files_ = listPcdFiles(property<std::string>("path"));
        loop_ = property<bool>("loop");
        frameId_ = property<std::string>("frame_id");
        waitFor_ = property<int64_t>("wait_for_subscribers");
        load(0); // a missing or malformed first file fails at init, naming the file
        log().info("{} PCD file(s), first {} ({} x {})", files_.size(), files_.front(), msg_.width(), msg_.height());
        timer_ = every(1.0 / property<double>("rate_hz"), [this] { tick(); });
    }

  private:
    void load(size_t i)
    {
        loadPcd(files_[i], cloud_);
        convert::fromPcl(cloud_, msg_);
        msg_.header().frame_id(frameId_);
        loaded_ = i;
    }

    void tick()
    {
        if (done_ || out_->subscribers() < waitFor_) return;
        if (loaded_ != next_) load(next_);
        msg_.header().stamp_ns(0); // stamped at publish
        out_->publish(msg_);
        setMetric("published", std::to_string(++published_));
        setMetric("file", files_[next_]);
        if (++next_ == files_.size()) {
            next_ = 0;
            if (!loop_) {
                done_ = true;
                cancel(timer_);
                log().info("published all {} file(s); not looping", files_.size());
            }
        }
    }

    std::optional<Output<msg::PointCloud>> out_;
    std::vector<std::string> files_;
    pcl::PointCloud<pcl::PointXYZRGBA> cloud_;
    msg::PointCloud msg_;
    std::string frameId_;
    size_t loaded_ = SIZE_MAX, next_ = 0;
    uint64_t published_ = 0;
    int64_t waitFor_ = 0;
    bool loop_ = true, done_ = false;
    TimerId timer_{};
};

} // namespace smx::pcd

SMX_REGISTER_COMPONENT(smx::pcd::PcdProvider, "PcdProvider")
