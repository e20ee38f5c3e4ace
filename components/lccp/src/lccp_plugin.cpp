// LccpSegmenter: the smx_lccp algorithm behind ports and properties (no algorithm here).
#include <smx/component.h>

#include <smx/convert/pcl.h>
#include <smx/lccp/lccp_segmenter.h>
#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <optional>

namespace smx::lccp {

class LccpSegmenterComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        const LccpParams d; // the defaults (the paper's, P1)
        m.description("LCCP segmentation (Stein et al., deliverable section 2.1): supervoxels + locally convex "
                      "connected patches, optional RANSAC ground-plane removal first");
        m.input<msg::PointCloud>("cloud").description("the cloud to segment (organized or not)");
        m.output<msg::LabeledPointCloud>("labels").description(
            "the input cloud with one segment label per point (0: none)");
        m.output<msg::SegmentGraph>("segments").description("segments (points, centroid, box) and their adjacency");
        m.enumeration("preset", "P1", {"P1", "P2"}).description("the paper's parameter set (appendix Tab. II)");
        m.property("voxel_resolution", 0.0).unit("m").range(0, 1).description("voxel size v (0: the preset's)");
        m.property("seed_resolution", 0.0)
            .unit("m")
            .range(0, 10)
            .description("supervoxel seed size s (0: the preset's)");
        m.property("concavity_tolerance_deg", double(d.concavity_tolerance_deg))
            .unit("deg")
            .range(0, 180)
            .description("beta_Thresh of the convexity criterion (eq. 1)")
            .dynamic();
        m.property("n_filter", -1).range(-1, 100000).description("noise filter size in supervoxels (-1: the preset's)");
        m.property("remove_ground_plane", d.remove_ground_plane)
            .description("remove the dominant (RANSAC) plane and what lies behind it first");
        m.property("ground_distance", double(d.ground_distance))
            .unit("m")
            .range(0.0001, 1)
            .description("points closer to the plane are ground");
        m.property("ground_sample_points", int64_t(d.ground_sample_points))
            .range(0, 10000000)
            .description("RANSAC hypotheses scored on about this many points, refined on all inliers; a plane with "
                         "more points behind it than in front is skipped (0: PCL's RANSAC on every point)");
        m.property("max_depth", double(d.max_depth))
            .unit("m")
            .range(0, 100)
            .description("points farther (camera z) get label 0 (0: no limit)");
        m.property("supervoxel_refinement", int64_t(d.supervoxel_refinement))
            .range(0, 10)
            .description("VCCS refinement iterations after supervoxel extraction (0: off)");
        m.property("use_single_camera_transform", d.use_single_camera_transform)
            .description("PCL supervoxels' camera-depth transform: voxels grow with the depth (v at 1 m)");
        m.enumeration("implementation", implementationName(d.implementation), {"pcl", "organized"})
            .description("supervoxels by PCL's SupervoxelClustering (the reference) or the organized implementation "
                         "(the same algorithm on a per-pixel voxel hash, two threads); LCCP is PCL's in both");
    }

    void onInit() override
    {
        labelsOut_.emplace(output<msg::LabeledPointCloud>("labels"));
        segmentsOut_.emplace(output<msg::SegmentGraph>("segments"));
        base_ = LccpParams::preset(property<std::string>("preset") == "P2" ? Preset::P2 : Preset::P1);
        if (double v = property<double>("voxel_resolution"); v > 0) base_.voxel_resolution = float(v);
        if (double s = property<double>("seed_resolution"); s > 0) base_.seed_resolution = float(s);
        if (int64_t n = property<int64_t>("n_filter"); n >= 0) base_.n_filter = unsigned(n);
        base_.remove_ground_plane = property<bool>("remove_ground_plane");
        base_.ground_distance = float(property<double>("ground_distance"));
        base_.ground_sample_points = unsigned(property<int64_t>("ground_sample_points"));
        base_.max_depth = float(property<double>("max_depth"));
        base_.use_single_camera_transform = property<bool>("use_single_camera_transform");
        base_.supervoxel_refinement = int(property<int64_t>("supervoxel_refinement"));
        base_.implementation = parseImplementation(property<std::string>("implementation"));
        log().info("LCCP v={} m s={} m n_filter={} ground={} (sample {}) max_depth={} m single_camera_transform={} "
                   "refinement={} implementation={}",
                   base_.voxel_resolution, base_.seed_resolution, base_.n_filter, base_.remove_ground_plane,
                   base_.ground_sample_points, base_.max_depth, base_.use_single_camera_transform,
                   base_.supervoxel_refinement, implementationName(base_.implementation));
        input<msg::PointCloud>("cloud").onMessage([this](const msg::PointCloud& m) { process(m); });
        // Topics are volatile: a labels reader that matches after the last cloud was segmented (a
        // verifier started or restarted later, slower matching with DDS Security) gets those labels
        // once it is seen, as the simulator does with its frame.
        every(0.05, [this] {
            const int readers = labelsOut_->subscribers();
            if (readers > labelReaders_ && !labeled_.labels().empty()) labelsOut_->publish(labeled_);
            labelReaders_ = readers;
        });
    }

  private:
    void process(const msg::PointCloud& m)
    {
        const auto t0 = std::chrono::steady_clock::now();
        LccpParams params = base_;
        params.concavity_tolerance_deg = float(property<double>("concavity_tolerance_deg")); // dynamic
        convert::toPcl(m, cloud_);
        const LccpResult r = LccpSegmenter(params).segment(cloud_);
        if (!r.warning.empty()) log().warn("cloud #{}: {}", m.header().seq(), r.warning);

        convert::fromPcl(cloud_, r.labels, labeled_);
        labeled_.header().stamp_ns(m.header().stamp_ns()); // end-to-end latency
        labeled_.header().frame_id(m.header().frame_id());
        fillGraph(m, r);
        // Counted before: a reader matched while these go out is sent them again by the timer.
        labelReaders_ = labelsOut_->subscribers();
        labelsOut_->publish(labeled_);
        segmentsOut_->publish(graph_);

        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        setMetric("segments", std::to_string(r.segments.size()));
        setMetric("supervoxels", std::to_string(r.supervoxels));
        setMetric("last_ms", fmt::format("{:.1f}", ms));
        log().info("cloud #{}: {} segments from {} supervoxels in {:.0f} ms (ground plane {:.0f}, supervoxels {:.0f}, "
                   "LCCP {:.0f})",
                   m.header().seq(), r.segments.size(), r.supervoxels, ms, 1000 * r.seconds_ground,
                   1000 * r.seconds_supervoxels, 1000 * r.seconds_lccp);
    }

    static msg::Vector3 vec(const std::array<float, 3>& a)
    {
        msg::Vector3 v;
        v.x(a[0]), v.y(a[1]), v.z(a[2]);
        return v;
    }

    void fillGraph(const msg::PointCloud& m, const LccpResult& r)
    {
        graph_.header().stamp_ns(m.header().stamp_ns());
        graph_.header().frame_id(m.header().frame_id());
        graph_.cloud_seq(m.header().seq());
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

    std::optional<Output<msg::LabeledPointCloud>> labelsOut_;
    std::optional<Output<msg::SegmentGraph>> segmentsOut_;
    int labelReaders_ = 0;
    LccpParams base_;
    pcl::PointCloud<pcl::PointXYZRGBA> cloud_;
    msg::LabeledPointCloud labeled_;
    msg::SegmentGraph graph_;
};

} // namespace smx::lccp

SMX_REGISTER_COMPONENT(smx::lccp::LccpSegmenterComponent, "LccpSegmenter")
