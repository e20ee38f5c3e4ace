// Ros2Bridge: smx topics mirrored as ROS 2 topics (rt/<name>, sensor_msgs/geometry_msgs types as
// ROS 2 puts them on DDS, idl/ros2/), and a ROS 2 camera driver's cloud or image pair published as
// an smx PointCloud. ROS 2 nodes (rmw_fastrtps, rmw_cyclonedds) see the bridge's topics in
// `ros2 topic list` and rviz2; no ROS 2 package is needed on either side.
#include <smx/component.h>
#include <smx/dds.h>

#include <smx/msg/registry_impl.h>
#include <smx/msg/type_support.h>
#include <smx/msg/types.h>
#include <smx/ros2_bridge/bridge_params.h>
#include <smx/ros2_bridge/point_cloud2.h>
#include <smx/ros2_bridge/ros_names.h>

#include "ros2_input.h"

#include <geometry_msgsPubSubTypes.h>
#include <sensor_msgsPubSubTypes.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <fmt/format.h>

#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>

namespace smx::ros2_bridge {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace ros_sensor = sensor_msgs::msg::dds_;
namespace ros_geometry = geometry_msgs::msg::dds_;

template <class RosHeader> void setHeader(RosHeader& h, const msg::Header& from)
{
    const RosTime t = toRosTime(from.stamp_ns());
    h.stamp().sec(t.sec);
    h.stamp().nanosec(t.nanosec);
    h.frame_id(from.frame_id());
}

// A ROS 2 type whose deserialize() refuses a sample Fast CDR cannot read (a bad encapsulation, a bool
// byte that is not 0 or 1) instead of throwing into the reader's take(), as smx's own types
// (smx/msg/registry_impl.h; found by tests/fuzz/fuzz_ros2_bridge).
template <class PubSub> msg::MessageType guardedRosType()
{
    msg::MessageType t = msg::foreignType<PubSub>();
    t.makeTopicType = []() -> fdds::TopicDataType* { return msg::withNameOnly(new msg::GuardedPubSub<PubSub>()); };
    return t;
}

// A PointCloud2 in smx's layout (point_cloud2.h) of width x height points; labels may be null.
void fillCloud2(ros_sensor::PointCloud2_& out, const msg::Header& header, uint32_t width, uint32_t height,
                const float* xyz, const uint8_t* rgb, const uint32_t* labels)
{
    setHeader(out.header(), header);
    out.height(height);
    out.width(width);
    const bool labeled = labels != nullptr;
    out.fields().clear();
    for (const Field& f : smxLayout(labeled)) {
        ros_sensor::PointField_ pf;
        pf.name(f.name);
        pf.offset(f.offset);
        pf.datatype(uint8_t(f.type));
        pf.count(f.count);
        out.fields().push_back(pf);
    }
    out.is_bigendian(false);
    out.point_step(pointStep(labeled));
    out.row_step(width * pointStep(labeled));
    const size_t points = size_t{width} * height;
    out.data().resize(points * pointStep(labeled));
    out.is_dense(packPoints(points, xyz, rgb, labels, out.data().data()));
}

// A cloud kept for the messages that name it (hypotheses by its header.seq, verified objects by its stamp).
struct KeptCloud
{
    uint64_t seq = 0;
    int64_t stamp = 0;
    std::string frameId;
    uint32_t width = 0, height = 0;
    std::vector<float> xyz;
    std::vector<uint8_t> rgb;
};

} // namespace

class Ros2Bridge : public Component, public fdds::DataReaderListener
{
  public:
    static void describe(ManifestBuilder& m)
    {
        const BridgeParams d;
        m.description("Mirrors smx topics as ROS 2 topics (rt/<name>: sensor_msgs/PointCloud2, Image, "
                      "geometry_msgs/PoseStamped) and publishes a ROS 2 camera's PointCloud2 or depth+colour "
                      "images as an smx PointCloud; no ROS 2 packages needed");
        m.input<msg::PointCloud>("cloud").optional().description(
            "mirrored as PointCloud2 (x y z rgb); hypotheses and verified objects take their points from it");
        m.input<msg::LabeledPointCloud>("labels").optional().description("mirrored as PointCloud2 (x y z rgb label)");
        m.input<msg::Image>("image").optional().description("mirrored as sensor_msgs/Image (encoding kept)");
        m.input<msg::HandPose>("pose").optional().description("the palm pose, mirrored as PoseStamped");
        m.input<msg::ObjectHypotheses>("hypotheses")
            .optional()
            .description("the hypotheses' points of the `cloud` whose header.seq is their cloud_seq, as PointCloud2 "
                         "(x y z rgb label = hypothesis id)");
        m.input<msg::VerifiedObject>("verified")
            .optional()
            .description(
                "the verified object's points of the `cloud` with its stamp, as PointCloud2 (label = object id)");
        m.output<msg::PointCloud>("camera").description("the ROS 2 camera's cloud (camera_*_ros_topic)");
        m.property("ros_domain", d.ros_domain)
            .range(-1, 232)
            .description("ROS_DOMAIN_ID of the ROS 2 side (-1: the host's domain)");
        const char* mirrored = "ROS 2 topic of the mirrored `{}` input (\"\": the smx topic it is wired to)";
        m.property("cloud_ros_topic", d.cloud_ros_topic).description(fmt::format(mirrored, "cloud"));
        m.property("labels_ros_topic", d.labels_ros_topic).description(fmt::format(mirrored, "labels"));
        m.property("image_ros_topic", d.image_ros_topic).description(fmt::format(mirrored, "image"));
        m.property("pose_ros_topic", d.pose_ros_topic).description(fmt::format(mirrored, "pose"));
        m.property("hypotheses_ros_topic", d.hypotheses_ros_topic).description(fmt::format(mirrored, "hypotheses"));
        m.property("verified_ros_topic", d.verified_ros_topic).description(fmt::format(mirrored, "verified"));
        m.property("camera_points_ros_topic", d.camera_points_ros_topic)
            .description("ROS 2 PointCloud2 topic published as `camera` (e.g. /camera/depth/color/points; \"\": none)");
        m.property("camera_depth_ros_topic", d.camera_depth_ros_topic)
            .description("ROS 2 depth Image (16UC1 or 32FC1) registered to the colour image (\"\": none)");
        m.property("camera_color_ros_topic", d.camera_color_ros_topic)
            .description("ROS 2 colour Image (rgb8, bgr8, rgba8, bgra8, mono8) paired with the depth image by stamp");
        m.property("camera_info_ros_topic", d.camera_info_ros_topic)
            .description("ROS 2 CameraInfo of the depth image (its K gives fx, fy, cx, cy)");
        m.property("camera_reliable", d.camera_reliable)
            .description("camera readers reliable (ROS 2's default profile; large clouds repaired), or best effort "
                         "(false: to match a driver publishing with the sensor-data profile)");
        m.property("depth_scale", d.depth_scale)
            .unit("m")
            .range(1e-6, 1)
            .description("metres per unit of a 16UC1 depth image");
        m.property("frame_id", d.frame_id)
            .description("header.frame_id of the camera clouds (\"\": the ROS message's)");
        m.property("pairing_timeout_s", d.pairing_timeout_s)
            .unit("s")
            .range(0.01, 60)
            .description("how long hypotheses and verified objects wait for the cloud they name");
    }

    ~Ros2Bridge() override { closeRos(); }

    void onInit() override
    {
        p_.ros_domain = property<int64_t>("ros_domain");
        p_.camera_points_ros_topic = property<std::string>("camera_points_ros_topic");
        p_.camera_depth_ros_topic = property<std::string>("camera_depth_ros_topic");
        p_.camera_color_ros_topic = property<std::string>("camera_color_ros_topic");
        p_.camera_info_ros_topic = property<std::string>("camera_info_ros_topic");
        p_.camera_reliable = property<bool>("camera_reliable");
        p_.depth_scale = property<double>("depth_scale");
        p_.frame_id = property<std::string>("frame_id");
        p_.pairing_timeout_s = property<double>("pairing_timeout_s");
        const bool images = !p_.camera_depth_ros_topic.empty() || !p_.camera_color_ros_topic.empty() ||
                            !p_.camera_info_ros_topic.empty();
        if (images && (p_.camera_depth_ros_topic.empty() || p_.camera_color_ros_topic.empty() ||
                       p_.camera_info_ros_topic.empty()))
            throw std::invalid_argument("camera_depth_ros_topic, camera_color_ros_topic and camera_info_ros_topic go "
                                        "together: set all three (or none)");
        if (images && !p_.camera_points_ros_topic.empty())
            throw std::invalid_argument("camera_points_ros_topic and the camera image topics are two ways to give "
                                        "the camera: set one of them");

        const int rosDomain = p_.ros_domain >= 0 ? int(p_.ros_domain) : domain();
        ros_ = std::make_unique<dds::Participant>(rosDomain, dds::kParticipantProfile, nullptr,
                                                  fdds::StatusMask::none(), "smx ros2 bridge " + name());
        camera_.emplace(output<msg::PointCloud>("camera"));

        mirrorCloud("cloud", "cloud_ros_topic", false);
        mirrorCloud("labels", "labels_ros_topic", true);
        mirror<msg::Image, ros_sensor::Image_PubSubType>(
            "image", "image_ros_topic",
            [this](const msg::Image& m) {
                ros_sensor::Image_ out;
                setHeader(out.header(), m.header());
                out.height(m.height());
                out.width(m.width());
                out.encoding(m.encoding());
                out.is_bigendian(0);
                out.step(m.step());
                out.data(m.data());
                write(imageWriter_, &out);
            },
            imageWriter_);
        mirror<msg::HandPose, ros_geometry::PoseStamped_PubSubType>(
            "pose", "pose_ros_topic",
            [this](const msg::HandPose& m) {
                ros_geometry::PoseStamped_ out;
                setHeader(out.header(), m.header());
                out.pose().position().x(m.palm().position().x());
                out.pose().position().y(m.palm().position().y());
                out.pose().position().z(m.palm().position().z());
                out.pose().orientation().x(m.palm().orientation().x());
                out.pose().orientation().y(m.palm().orientation().y());
                out.pose().orientation().z(m.palm().orientation().z());
                out.pose().orientation().w(m.palm().orientation().w());
                write(poseWriter_, &out);
            },
            poseWriter_);
        mirror<msg::ObjectHypotheses, ros_sensor::PointCloud2_PubSubType>(
            "hypotheses", "hypotheses_ros_topic",
            [this](const msg::ObjectHypotheses& m) {
                pendingHypotheses_.push_back({m, now()});
                flushPending();
            },
            hypothesesWriter_);
        mirror<msg::VerifiedObject, ros_sensor::PointCloud2_PubSubType>(
            "verified", "verified_ros_topic",
            [this](const msg::VerifiedObject& m) {
                pendingVerified_.push_back({m, now()});
                flushPending();
            },
            verifiedWriter_);
        if ((hypothesesWriter_ || verifiedWriter_) && !cloudWriter_)
            throw std::invalid_argument("the hypotheses and verified inputs take their points from the `cloud` "
                                        "input: wire it too (to the cloud they were computed from)");
        if (hypothesesWriter_ || verifiedWriter_) every(0.1, [this] { flushPending(); });

        if (!p_.camera_points_ros_topic.empty() || images) {
            setMetric("camera_in", "0");
            setMetric("camera_invalid", "0");
            setMetric("camera_invalid_kinds", "");
        }
        if (!p_.camera_points_ros_topic.empty()) {
            pointsReader_ = rosReader<ros_sensor::PointCloud2_PubSubType>(p_.camera_points_ros_topic);
            log().info("camera in: ROS 2 PointCloud2 {} -> {}", p_.camera_points_ros_topic, camera_->topic());
        } else if (images) {
            depthReader_ = rosReader<ros_sensor::Image_PubSubType>(p_.camera_depth_ros_topic);
            colorReader_ = rosReader<ros_sensor::Image_PubSubType>(p_.camera_color_ros_topic);
            infoReader_ = rosReader<ros_sensor::CameraInfo_PubSubType>(p_.camera_info_ros_topic);
            log().info("camera in: ROS 2 depth {} + colour {} (paired by stamp), intrinsics from {} -> {}",
                       p_.camera_depth_ros_topic, p_.camera_color_ros_topic, p_.camera_info_ros_topic,
                       camera_->topic());
        }
        // ROS 2 subscribers of the mirrored topics, for monitors and scripts (metrics.ros2_subscribers).
        every(0.2, [this] {
            int readers = 0;
            for (fdds::DataWriter* w :
                 {cloudWriter_, labelsWriter_, imageWriter_, poseWriter_, hypothesesWriter_, verifiedWriter_}) {
                fdds::PublicationMatchedStatus st;
                if (w && w->get_publication_matched_status(st) == ReturnCode_t::RETCODE_OK) readers += st.current_count;
            }
            setMetric("ros2_subscribers", std::to_string(readers));
        });
        log().info("ROS 2 side on domain {}: {} topic(s) mirrored{}", rosDomain, mirrored_.size(),
                   mirrored_.empty() ? "" : ": " + fmt::format("{}", fmt::join(mirrored_, ", ")));
    }

    void onExit() override { closeRos(); }

    // DataReaderListener (Fast DDS's thread): the camera in.
    void on_data_available(fdds::DataReader* reader) override
    {
        try {
            if (reader == pointsReader_)
                takeCloud2(reader);
            else if (reader == infoReader_)
                takeInfo(reader);
            else
                takeImage(reader, reader == depthReader_);
        } catch (const std::exception& e) {
            warnOnce(std::string("camera in: ") + e.what());
        }
    }

  private:
    // A message that waits for the cloud it names, since when (s, steady clock).
    template <class Message> struct Pending
    {
        Message message;
        double since;
    };

    static double now()
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    }

    // The ROS 2 topic of an input: its property, else the smx topic it is wired to.
    std::string rosTopicOf(const std::string& smxTopic, const std::string& property) const
    {
        const std::string set = this->property<std::string>(property);
        return set.empty() ? smxTopic : set;
    }

    template <class PubSub> fdds::DataWriter* rosWriter(const std::string& rosTopic)
    {
        static const msg::MessageType type = guardedRosType<PubSub>();
        fdds::DataWriter* w = ros_->createWriter(ddsTopic(rosTopic), type, "smx_ros2_writer");
        mirrored_.push_back(rosTopic);
        return w;
    }

    template <class PubSub> fdds::DataReader* rosReader(const std::string& rosTopic)
    {
        static const msg::MessageType type = guardedRosType<PubSub>();
        return ros_->createReader(ddsTopic(rosTopic), type,
                                  p_.camera_reliable ? "smx_ros2_reader" : "smx_ros2_reader_best_effort", this);
    }

    // Whether an input is wired in the scenario: one left out reads its default topic /<component>/<port>
    // and is not mirrored.
    bool wired(const std::string& port, const std::string& topic) const { return topic != "/" + name() + "/" + port; }

    // An input wired in the scenario gets its ROS 2 writer and its callback; one left unwired nothing.
    template <class T, class PubSub, class F>
    void mirror(const std::string& port, const std::string& property, F&& callback, fdds::DataWriter*& writer)
    {
        Input<T> in = input<T>(port);
        if (!wired(port, in.topic())) return;
        writer = rosWriter<PubSub>(rosTopicOf(in.topic(), property));
        in.onMessage(std::forward<F>(callback));
    }

    void mirrorCloud(const std::string& port, const std::string& property, bool labeled)
    {
        fdds::DataWriter*& w = labeled ? labelsWriter_ : cloudWriter_;
        auto view = [this, labeled](const CloudView& v) {
            if (!labeled && (hypothesesWriter_ || verifiedWriter_)) keep(v);
            fdds::DataWriter* writer = labeled ? labelsWriter_ : cloudWriter_;
            ros_sensor::PointCloud2_& out = labeled ? labelsOut_ : cloudOut_;
            fillCloud2(out, *v.header, v.width, v.height, v.xyz, v.rgb, v.labels);
            write(writer, &out);
            const uint64_t n = ++(labeled ? labelsOutCount_ : cloudsOut_);
            setMetric(labeled ? "labels_out" : "cloud_out", std::to_string(n));
            if (n == 1) {
                fdds::PublicationMatchedStatus st;
                writer->get_publication_matched_status(st);
                log().info("first {}x{} cloud mirrored to {} ({} ROS 2 subscriber(s))", v.width, v.height,
                           writer->get_topic()->get_name(), st.current_count);
            }
            if (!labeled) flushPending();
        };
        if (labeled) {
            Input<msg::LabeledPointCloud> in = input<msg::LabeledPointCloud>(port);
            if (!wired(port, in.topic())) return;
            w = rosWriter<ros_sensor::PointCloud2_PubSubType>(rosTopicOf(in.topic(), property));
            in.onView(view);
        } else {
            Input<msg::PointCloud> in = input<msg::PointCloud>(port);
            if (!wired(port, in.topic())) return;
            w = rosWriter<ros_sensor::PointCloud2_PubSubType>(rosTopicOf(in.topic(), property));
            in.onView(view);
        }
    }

    void write(fdds::DataWriter* w, void* sample)
    {
        if (w && !w->write(sample)) warnOnce(fmt::format("cannot write on {}", w->get_topic()->get_name()));
    }

    void keep(const CloudView& v)
    {
        KeptCloud c;
        c.seq = v.header->seq();
        c.stamp = v.header->stamp_ns();
        c.frameId = v.header->frame_id();
        c.width = v.width;
        c.height = v.height;
        c.xyz.assign(v.xyz, v.xyz + 3 * v.points());
        c.rgb.assign(v.rgb, v.rgb + 3 * v.points());
        if (kept_.size() >= 8) kept_.pop_front();
        kept_.push_back(std::move(c));
    }

    // A PointCloud2 of some points of a kept cloud, each with a label.
    void publishSubset(fdds::DataWriter* w, const KeptCloud& c, int64_t stamp,
                       const std::vector<std::pair<uint32_t, uint32_t>>& pointLabels)
    {
        msg::Header h;
        h.stamp_ns(stamp);
        h.frame_id(c.frameId);
        std::vector<float> xyz;
        std::vector<uint8_t> rgb;
        std::vector<uint32_t> labels;
        for (const auto& [index, label] : pointLabels) {
            if (index >= size_t{c.width} * c.height) continue;
            xyz.insert(xyz.end(), &c.xyz[3 * size_t{index}], &c.xyz[3 * size_t{index}] + 3);
            rgb.insert(rgb.end(), &c.rgb[3 * size_t{index}], &c.rgb[3 * size_t{index}] + 3);
            labels.push_back(label);
        }
        ros_sensor::PointCloud2_ out;
        static const uint32_t noLabel = 0; // an empty set keeps the labeled layout (data() may be null)
        fillCloud2(out, h, uint32_t(labels.size()), 1, xyz.data(), rgb.data(),
                   labels.empty() ? &noLabel : labels.data());
        write(w, &out);
    }

    // Hypotheses and verified objects whose cloud has come are mirrored; those that waited longer than
    // pairing_timeout_s are dropped, with a warning naming what they waited for.
    void flushPending()
    {
        const double t = now();
        for (auto it = pendingHypotheses_.begin(); it != pendingHypotheses_.end();) {
            const msg::ObjectHypotheses& m = it->message;
            const KeptCloud* c = find([&](const KeptCloud& k) { return k.seq == m.cloud_seq(); });
            if (c) {
                std::vector<std::pair<uint32_t, uint32_t>> points;
                for (const msg::ObjectHypothesis& h : m.hypotheses())
                    for (uint32_t i : h.point_indices())
                        points.emplace_back(i, h.id());
                publishSubset(hypothesesWriter_, *c, c->stamp, points);
            } else if (t - it->since < p_.pairing_timeout_s) {
                ++it;
                continue;
            } else {
                log().warn("hypotheses of cloud seq {}: no such cloud on the `cloud` input within {} s; not mirrored",
                           m.cloud_seq(), p_.pairing_timeout_s);
            }
            it = pendingHypotheses_.erase(it);
        }
        for (auto it = pendingVerified_.begin(); it != pendingVerified_.end();) {
            const msg::VerifiedObject& m = it->message;
            const KeptCloud* c = find([&](const KeptCloud& k) { return k.stamp == m.header().stamp_ns(); });
            if (c) {
                std::vector<std::pair<uint32_t, uint32_t>> points;
                for (uint32_t i : m.point_indices())
                    points.emplace_back(i, m.object_id());
                publishSubset(verifiedWriter_, *c, c->stamp, points);
            } else if (t - it->since < p_.pairing_timeout_s) {
                ++it;
                continue;
            } else {
                log().warn(
                    "verified object {}: no cloud of its stamp {} on the `cloud` input within {} s; not mirrored",
                    m.object_id(), m.header().stamp_ns(), p_.pairing_timeout_s);
            }
            it = pendingVerified_.erase(it);
        }
    }

    template <class P> const KeptCloud* find(P&& pred) const
    {
        for (auto it = kept_.rbegin(); it != kept_.rend(); ++it)
            if (pred(*it)) return &*it;
        return nullptr;
    }

    // ---- camera in (on Fast DDS's listener thread; the camera output is the only port used there) ----

    void publishCamera(const RosTime& stamp, const std::string& frameId)
    {
        cameraMsg_.header().stamp_ns(fromRosTime(stamp));
        cameraMsg_.header().frame_id(p_.frame_id.empty() ? frameId : p_.frame_id);
        if (!camera_->publish(cameraMsg_)) warnOnce("cannot publish on " + camera_->topic());
        setMetric("camera_in", std::to_string(++cameraIn_));
    }

    // A ROS 2 camera topic's samples, taken and refused (by kind), shown as a port of the bridge in
    // ComponentStatus ("ROS 2 <topic>", invalid and invalid_kinds as for smx's inputs).
    void countRos(const std::string& rosTopic, const char* type, fdds::DataReader* r, const std::string* invalidKind)
    {
        ForeignPort f;
        {
            std::lock_guard<std::mutex> lock(rosPortsMutex_);
            RosPortCounts& c = rosPorts_[rosTopic];
            ++c.count;
            if (invalidKind) {
                ++c.invalid;
                ++c.kinds[*invalidKind];
            }
            f.count = c.count;
            f.invalid = c.invalid;
            f.invalid_kinds = c.kinds;
        }
        f.name = "ROS 2 " + rosTopic;
        f.topic = rosTopic.find(" + ") == std::string::npos ? ddsTopic(rosTopic) : rosTopic;
        f.type_name = std::string("sensor_msgs::msg::dds_::") + type + "_";
        f.is_input = true;
        if (r) {
            fdds::SubscriptionMatchedStatus st;
            r->get_subscription_matched_status(st);
            f.matched = st.current_count;
        }
        reportForeignPort(f);
    }

    // A sample of another vendor that cannot be read: counted by kind (metrics camera_invalid and
    // camera_invalid_kinds), the first of each kind logged with what is wrong, nothing published.
    void refuse(const std::string& topic, const char* type, const Problem& p, fdds::DataReader* r)
    {
        countRos(topic, std::string(type) == "image pair" ? "Image" : type, r, &p.kind);
        if (refusals_.count(p.kind))
            log().warn("{}: {} refused ({}): {} (counted in metrics camera_invalid; logged once per kind)", topic, type,
                       p.kind, p.detail);
        setMetric("camera_invalid", std::to_string(refusals_.total()));
        setMetric("camera_invalid_kinds", refusals_.kinds());
    }

    void takeCloud2(fdds::DataReader* r)
    {
        fdds::SampleInfo info;
        while (r->take_next_sample(&cloud2In_, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            const ros_sensor::PointCloud2_& m = cloud2In_;
            const Problem p = readCloud2(m, cameraMsg_.xyz(), cameraMsg_.rgb());
            if (p.ok()) countRos(p_.camera_points_ros_topic, "PointCloud2", r, nullptr);
            if (!p.ok()) {
                refuse(p_.camera_points_ros_topic, "PointCloud2", p, r);
                continue;
            }
            cameraMsg_.width(m.width());
            cameraMsg_.height(m.height());
            publishCamera({m.header().stamp().sec(), m.header().stamp().nanosec()}, m.header().frame_id());
        }
    }

    void takeInfo(fdds::DataReader* r)
    {
        fdds::SampleInfo info;
        ros_sensor::CameraInfo_ m;
        while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            const Intrinsics k = intrinsicsOf(m);
            const Problem p = checkIntrinsics(k);
            if (p.ok()) countRos(p_.camera_info_ros_topic, "CameraInfo", r, nullptr);
            if (!p.ok()) {
                refuse(p_.camera_info_ros_topic, "CameraInfo", p, r); // the last good intrinsics stay
                continue;
            }
            std::lock_guard<std::mutex> lock(imagesMutex_);
            intrinsics_ = k;
        }
        std::lock_guard<std::mutex> lock(imagesMutex_);
        pairImages();
    }

    // Depth and colour are paired by their stamp (never by arrival): each waits in a short queue for
    // its partner; intrinsics come from the CameraInfo (the same for every frame). An image that
    // cannot be read is refused on arrival, not queued.
    void takeImage(fdds::DataReader* r, bool depth)
    {
        fdds::SampleInfo info;
        ros_sensor::Image_ m;
        while (r->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
            if (!info.valid_data) continue;
            const Problem p = checkImage(viewOf(m), depth);
            if (p.ok()) countRos(depth ? p_.camera_depth_ros_topic : p_.camera_color_ros_topic, "Image", r, nullptr);
            if (!p.ok()) {
                refuse(depth ? p_.camera_depth_ros_topic : p_.camera_color_ros_topic, "Image", p, r);
                continue;
            }
            std::lock_guard<std::mutex> lock(imagesMutex_);
            auto& q = depth ? depthQueue_ : colorQueue_;
            q.push_back(m);
            if (q.size() > 8) q.pop_front();
            pairImages();
        }
    }

    void pairImages()
    {
        if (!intrinsics_) return;
        for (auto d = depthQueue_.begin(); d != depthQueue_.end(); ++d) {
            for (auto c = colorQueue_.begin(); c != colorQueue_.end(); ++c) {
                if (d->header().stamp().sec() != c->header().stamp().sec() ||
                    d->header().stamp().nanosec() != c->header().stamp().nanosec())
                    continue;
                const Problem p = readImages(*d, *c, *intrinsics_, p_.depth_scale, cameraMsg_.xyz(), cameraMsg_.rgb());
                if (p.ok()) {
                    cameraMsg_.width(d->width());
                    cameraMsg_.height(d->height());
                    publishCamera({d->header().stamp().sec(), d->header().stamp().nanosec()}, d->header().frame_id());
                } else {
                    refuse(p_.camera_depth_ros_topic + " + " + p_.camera_color_ros_topic, "image pair", p, depthReader_);
                }
                // This pair and everything older in both queues are done.
                depthQueue_.erase(depthQueue_.begin(), std::next(d));
                colorQueue_.erase(colorQueue_.begin(), std::next(c));
                return pairImages();
            }
        }
    }

    void warnOnce(const std::string& what)
    {
        std::lock_guard<std::mutex> lock(warnedMutex_);
        if (warned_.insert(what).second) log().warn("{}", what);
    }

    void closeRos()
    {
        // Listeners stop before the members they use go away.
        if (ros_) ros_.reset();
    }

    BridgeParams p_;
    std::unique_ptr<dds::Participant> ros_;
    std::optional<Output<msg::PointCloud>> camera_;
    std::vector<std::string> mirrored_;
    fdds::DataWriter *cloudWriter_ = nullptr, *labelsWriter_ = nullptr, *imageWriter_ = nullptr, *poseWriter_ = nullptr,
                     *hypothesesWriter_ = nullptr, *verifiedWriter_ = nullptr;
    fdds::DataReader *pointsReader_ = nullptr, *depthReader_ = nullptr, *colorReader_ = nullptr, *infoReader_ = nullptr;
    ros_sensor::PointCloud2_ cloudOut_, labelsOut_, cloud2In_;
    msg::PointCloud cameraMsg_;
    std::deque<KeptCloud> kept_;
    std::deque<Pending<msg::ObjectHypotheses>> pendingHypotheses_;
    std::deque<Pending<msg::VerifiedObject>> pendingVerified_;
    std::mutex imagesMutex_;
    std::deque<ros_sensor::Image_> depthQueue_, colorQueue_;
    std::optional<Intrinsics> intrinsics_;
    uint64_t cameraIn_ = 0, cloudsOut_ = 0, labelsOutCount_ = 0;
    Refusals refusals_;
    struct RosPortCounts
    {
        uint64_t count = 0, invalid = 0;
        std::map<std::string, uint64_t> kinds;
    };
    std::mutex rosPortsMutex_;
    std::map<std::string, RosPortCounts> rosPorts_;  // ROS 2 camera topic -> its samples
    std::mutex warnedMutex_;
    std::set<std::string> warned_;
};

} // namespace smx::ros2_bridge

SMX_REGISTER_COMPONENT(smx::ros2_bridge::Ros2Bridge, "Ros2Bridge")
