// LccpSegmenter: the smx_lccp algorithm behind ports and properties (no algorithm here).
#include <smx/component.h>

#include <smx/perception/pcl.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <vector>

namespace smx::lccp {

namespace {

// What the component's properties set: the preset (appendix Tab. II) and, over it, voxel and seed size
// and n_filter when set (0 / -1: the preset's), and LccpParams' other members (their defaults are the
// paper's, lccp_segmenter.h).
enum class Scale { Auto, Table, Room };

struct Settings
{
    // auto: the room settings (LccpParams::roomScale) for a cloud whose median depth is beyond
    // room_depth, the table-top ones (the preset and the properties below) otherwise.
    Scale scale = Scale::Auto;
    double room_depth = 2.0;  // m; mOSD's and the simulator's table tops lie within 1.7 m, rooms beyond
    Preset preset = Preset::P1;
    double voxel_resolution = 0; // m; 0: the preset's
    double seed_resolution = 0;  // m; 0: the preset's
    int64_t n_filter = -1;       // -1: the preset's
    // "implementation" (an enum, bound to a member of Settings itself): LccpParams::implementation,
    // whose default it reads.
    Implementation implementation = LccpParams{}.implementation;
    LccpParams lccp;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bindEnum("scale", &Settings::scale, {{"auto", Scale::Auto}, {"table", Scale::Table}, {"room", Scale::Room}})
            .description("table: the preset and the properties below; room: the room settings (P2 seeds, 1.5 cm "
                         "depth-dependent voxels, max_depth 5 m, ground removed; README); auto: room for a cloud "
                         "whose median depth is beyond room_depth");
        b.bind("room_depth", &Settings::room_depth)
            .unit("m")
            .range(0.1, 100)
            .description("scale auto: the median depth beyond which a cloud gets the room settings");
        b.bindEnum("preset", &Settings::preset, {{"P1", Preset::P1}, {"P2", Preset::P2}})
            .description("the paper's parameter set (appendix Tab. II)");
        b.bind("voxel_resolution", &Settings::voxel_resolution)
            .unit("m")
            .range(0, 1)
            .description("voxel size v (0: the preset's)");
        b.bind("seed_resolution", &Settings::seed_resolution)
            .unit("m")
            .range(0, 10)
            .description("supervoxel seed size s (0: the preset's)");
        b.bind<float>("concavity_tolerance_deg", [](Settings& s) -> float& { return s.lccp.concavity_tolerance_deg; })
            .unit("deg")
            .range(0, 180)
            .description("beta_Thresh of the convexity criterion (eq. 1)")
            .dynamic();
        b.bind("n_filter", &Settings::n_filter)
            .range(-1, 100000)
            .description("noise filter size in supervoxels (-1: the preset's)");
        b.bind<bool>("remove_ground_plane", [](Settings& s) -> bool& { return s.lccp.remove_ground_plane; })
            .description("remove the dominant (RANSAC) plane and what lies behind it first");
        b.bind<float>("ground_distance", [](Settings& s) -> float& { return s.lccp.ground_distance; })
            .unit("m")
            .range(0.0001, 1)
            .description("points closer to the plane are ground");
        b.bind<unsigned>("ground_sample_points", [](Settings& s) -> unsigned& { return s.lccp.ground_sample_points; })
            .range(0, 10000000)
            .description("RANSAC hypotheses scored on about this many points, refined on all inliers; a plane with "
                         "more points behind it than in front is skipped (0: PCL's RANSAC on every point)");
        b.bind<float>("max_depth", [](Settings& s) -> float& { return s.lccp.max_depth; })
            .unit("m")
            .range(0, 100)
            .description("points farther (camera z) get label 0 (0: no limit)");
        b.bind<int>("supervoxel_refinement", [](Settings& s) -> int& { return s.lccp.supervoxel_refinement; })
            .range(0, 10)
            .description("VCCS refinement iterations after supervoxel extraction (0: off)");
        b.bind<bool>("use_single_camera_transform",
                     [](Settings& s) -> bool& { return s.lccp.use_single_camera_transform; })
            .description("PCL supervoxels' camera-depth transform: voxels grow with the depth (v at 1 m)");
        b.bindEnum("implementation", &Settings::implementation,
                   {{implementationName(Implementation::Pcl), Implementation::Pcl},
                    {implementationName(Implementation::Organized), Implementation::Organized}})
            .description("supervoxels by PCL's SupervoxelClustering (the reference) or the organized implementation "
                         "(the same algorithm on a per-pixel voxel hash, two threads); LCCP is PCL's in both");
    });
}

} // namespace

class LccpSegmenterComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("LCCP segmentation (Stein et al., deliverable section 2.1): supervoxels + locally convex "
                      "connected patches, optional RANSAC ground-plane removal first");
        m.input<msg::PointCloud>("cloud").description("the cloud to segment (organized or not)");
        m.output<msg::LabeledPointCloud>("labels").description(
            "the input cloud with one segment label per point (0: none)");
        m.output<msg::SegmentGraph>("segments").description("segments (points, centroid, box) and their adjacency");
        bindings().declare(m);
    }

    void onInit() override
    {
        labelsOut_.emplace(output<msg::LabeledPointCloud>("labels"));
        segmentsOut_.emplace(output<msg::SegmentGraph>("segments"));
        // The preset's parameters, then every bound property over them (the preset read by the first pass).
        applyProperties(bindings(), settings_);
        settings_.lccp = LccpParams::preset(settings_.preset);
        applyProperties(bindings(), settings_);
        LccpParams& p = settings_.lccp;
        if (settings_.voxel_resolution > 0) p.voxel_resolution = float(settings_.voxel_resolution);
        if (settings_.seed_resolution > 0) p.seed_resolution = float(settings_.seed_resolution);
        if (settings_.n_filter >= 0) p.n_filter = unsigned(settings_.n_filter);
        p.implementation = settings_.implementation;
        log().info("LCCP v={} m s={} m n_filter={} ground={} (sample {}) max_depth={} m single_camera_transform={} "
                   "refinement={} implementation={}",
                   p.voxel_resolution, p.seed_resolution, p.n_filter, p.remove_ground_plane, p.ground_sample_points,
                   p.max_depth, p.use_single_camera_transform, p.supervoxel_refinement,
                   implementationName(p.implementation));
        const std::string topic = input<msg::PointCloud>("cloud").topic();
        if (views_) {
            // A view: its points are copied once, into the PCL cloud that is segmented (and kept).
            input<msg::PointCloud>("cloud").onView([this, topic](const CloudView& v) {
                toPcl(v, cloud_);
                countCloudCopy(topic, "segmenter: view -> PCL", v.points(), v.header->stamp_ns());
                if (!v.intact()) {
                    // Overwritten while copied (the port counts it and logs the first): cloud_ is torn, so
                    // the last labels cannot be sent again from it.
                    labels_.clear();
                    return;
                }
                process(*v.header);
            });
        } else {
            // The copying path, as it was ($SMX_CLOUD_VIEWS=off): the port's message, converted.
            input<msg::PointCloud>("cloud").onMessage([this, topic](const msg::PointCloud& m) {
                perception::toPcl(m, cloud_);
                countCloudCopy(topic, "segmenter: message -> PCL", m.width() * size_t{m.height()}, m.header().stamp_ns());
                process(m.header());
            });
        }
        // Topics are volatile: a labels reader that matches after the last cloud was segmented (a
        // verifier started or restarted later, slower matching with DDS Security) gets those labels
        // once it is seen, as the simulator does with its frame.
        every(0.05, [this] {
            const int readers = labelsOut_->subscribers();
            if (readers > labelReaders_ && !labels_.empty()) publishLabels();
            labelReaders_ = readers;
        });
    }

  private:
    // As perception::toPcl of a message: frame id and stamp (us), width x height, alpha 255, is_dense
    // when every point is finite.
    static void toPcl(const CloudView& v, pcl::PointCloud<pcl::PointXYZRGBA>& out)
    {
        const size_t n = v.points();
        out.header.frame_id = v.header->frame_id();
        out.header.stamp = v.header->stamp_ns() > 0 ? uint64_t(v.header->stamp_ns()) / 1000 : 0;
        out.points.resize(n);
        out.width = v.width;
        out.height = v.height;
        bool dense = true;
        for (size_t i = 0; i < n; ++i) {
            pcl::PointXYZRGBA& p = out.points[i];
            p.x = v.xyz[3 * i];
            p.y = v.xyz[3 * i + 1];
            p.z = v.xyz[3 * i + 2];
            p.r = v.rgb[3 * i];
            p.g = v.rgb[3 * i + 1];
            p.b = v.rgb[3 * i + 2];
            p.a = 255;
            dense &= std::isfinite(p.x) & std::isfinite(p.y) & std::isfinite(p.z);
        }
        out.is_dense = dense;
    }

    // The table-top parameters, or the room settings (with the properties' beta, implementation,
    // ground distance and refinement) by `scale`; a change of choice is logged.
    LccpParams paramsFor(const msg::Header& h)
    {
        bool room = settings_.scale == Scale::Room;
        float depth = 0;
        if (settings_.scale == Scale::Auto) {
            depth = medianDepth(cloud_);
            room = depth > settings_.room_depth;
        }
        LccpParams p = settings_.lccp;
        if (room) {
            const LccpParams& t = settings_.lccp;
            p = LccpParams::roomScale();
            p.concavity_tolerance_deg = t.concavity_tolerance_deg;
            p.implementation = t.implementation;
            p.ground_distance = t.ground_distance;
            p.ground_sample_points = t.ground_sample_points;
            p.supervoxel_refinement = t.supervoxel_refinement;
        }
        if (!chosen_ || room != room_) {
            if (settings_.scale == Scale::Auto)
                log().info("cloud #{}: median depth {:.2f} m {} room_depth {} m: the {} settings (scale: auto)",
                           h.seq(), depth, room ? ">" : "<=", settings_.room_depth, room ? "room" : "table-top");
            chosen_ = true;
            room_ = room;
        }
        setMetric("scale", room ? "room" : "table");
        return p;
    }

    // cloud_: the cloud of header `h`, converted.
    void process(const msg::Header& h)
    {
        const auto t0 = std::chrono::steady_clock::now();
        applyDynamicProperties(bindings(), settings_); // concavity_tolerance_deg
        const LccpResult r = LccpSegmenter(paramsFor(h)).segment(cloud_);
        if (!r.warning.empty()) log().warn("cloud #{}: {}", h.seq(), r.warning);

        labels_ = r.labels;
        labelsHeader_ = h;
        fillGraph(h, r);
        // Counted before: a reader matched while these go out is sent them again by the timer.
        labelReaders_ = labelsOut_->subscribers();
        publishLabels();
        segmentsOut_->publish(graph_);

        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        setMetric("segments", std::to_string(r.segments.size()));
        setMetric("supervoxels", std::to_string(r.supervoxels));
        setMetric("last_ms", fmt::format("{:.1f}", ms));
        log().info("cloud #{}: {} segments from {} supervoxels in {:.0f} ms (ground plane {:.0f}, supervoxels {:.0f}, "
                   "LCCP {:.0f})",
                   h.seq(), r.segments.size(), r.supervoxels, ms, 1000 * r.seconds_ground,
                   1000 * r.seconds_supervoxels, 1000 * r.seconds_lccp);
    }

    // The last cloud segmented (cloud_) with its labels (labels_), stamped and framed as its input:
    // filled into a loan (by view: the one copy of the labeled cloud), else into a message as before.
    void publishLabels()
    {
        const int64_t stamp = labelsHeader_.stamp_ns();  // end-to-end latency
        if (!views_) {
            perception::fromPcl(cloud_, labels_, labeled_);
            countCloudCopy(labelsOut_->topic(), "segmenter: PCL -> message", labels_.size(), stamp);
            labeled_.header().stamp_ns(stamp);
            labeled_.header().frame_id(labelsHeader_.frame_id());
            labelsOut_->publish(labeled_);
            return;
        }
        CloudLoan loan = labelsOut_->loan(cloud_.width, cloud_.height);
        const size_t n = loan.points();
        if (n != cloud_.size() || n != labels_.size())
            throw std::logic_error(fmt::format("labels of {} points for a cloud of {}", labels_.size(), cloud_.size()));
        float* xyz = loan.xyz();
        uint8_t* rgb = loan.rgb();
        uint32_t* labels = loan.labels();
        for (size_t i = 0; i < n; ++i) {
            const pcl::PointXYZRGBA& p = cloud_.points[i];
            xyz[3 * i] = p.x, xyz[3 * i + 1] = p.y, xyz[3 * i + 2] = p.z;
            rgb[3 * i] = p.r, rgb[3 * i + 1] = p.g, rgb[3 * i + 2] = p.b;
            labels[i] = labels_[i];
        }
        countCloudCopy(labelsOut_->topic(), "segmenter: PCL -> loan", n, stamp);
        loan.frameId = labelsHeader_.frame_id();
        loan.stampNs = stamp;
        if (!labelsOut_->publish(loan)) log().warn("could not publish the labels on {}", labelsOut_->topic());
    }

    static msg::Vector3 vec(const std::array<float, 3>& a)
    {
        msg::Vector3 v;
        v.x(a[0]), v.y(a[1]), v.z(a[2]);
        return v;
    }

    void fillGraph(const msg::Header& h, const LccpResult& r)
    {
        graph_.header().stamp_ns(h.stamp_ns());
        graph_.header().frame_id(h.frame_id());
        graph_.cloud_seq(h.seq());
        graph_.segments().clear();
        for (const Segment& s : r.segments) {
            msg::Segment out;
            out.label(s.label);
            out.points(s.points);
            out.supervoxels(s.supervoxels);
            out.centroid(vec(s.centroid));
            out.bbox_min(vec(s.bbox_min));
            out.bbox_max(vec(s.bbox_max));
            graph_.segments().push_back(out);
        }
        graph_.edge_a().clear();
        graph_.edge_b().clear();
        for (const auto& [a, b] : r.adjacency) {
            graph_.edge_a().push_back(a);
            graph_.edge_b().push_back(b);
        }
        graph_.ground_points(static_cast<uint32_t>(r.ground_points));
        graph_.warning(r.warning);
        graph_.ground_ms(1000 * r.seconds_ground);
        graph_.supervoxel_ms(1000 * r.seconds_supervoxels);
        graph_.lccp_ms(1000 * r.seconds_lccp);
    }

    bool room_ = false, chosen_ = false;
    std::optional<Output<msg::LabeledPointCloud>> labelsOut_;
    std::optional<Output<msg::SegmentGraph>> segmentsOut_;
    int labelReaders_ = 0;
    Settings settings_; // settings_.lccp: the parameters segmented with
    pcl::PointCloud<pcl::PointXYZRGBA> cloud_;
    bool views_ = cloudViewsOn();     // clouds by view and labels from loans ($SMX_CLOUD_VIEWS)
    std::vector<uint32_t> labels_;     // of cloud_, the last cloud segmented (empty: none to send again)
    msg::Header labelsHeader_;         // that cloud's
    msg::LabeledPointCloud labeled_;   // the copying path: the labels message, as before
    msg::SegmentGraph graph_;
};

} // namespace smx::lccp

SMX_REGISTER_COMPONENT(smx::lccp::LccpSegmenterComponent, "LccpSegmenter")
