// EdgeDetector: smx_ecsad's edge pipeline (ECSAD, forest or curvature confidence, smoothing,
// non-maximum suppression) behind ports and properties (no algorithm here).
#include <smx/component.h>

#include <smx/perception/pcl.h>
#include <smx/ecsad/edges.h>
#include <smx/msg/types.h>

#include <fmt/format.h>

#include <cmath>
#include <optional>

namespace smx::ecsad {

namespace {

enum class Confidence { Forest, Curvature };

// What the component's properties set: the detector's parameters (their defaults are the paper's, in
// edges.h and ecsad_estimation.h) and the plugin's own: which confidence, and the forest's file.
struct Settings
{
    DetectorParams detector;
    Confidence confidence = Confidence::Forest;
    std::string model_file = "config/models/ecsad_edges.yml.gz";
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind<float>("resolution", [](Settings& s) -> float& { return s.detector.estimation.resolution; })
            .unit("m")
            .range(0.0005, 0.1)
            .description("down-sampling (section 4: 4 mm)");
        b.bind<float>("support_radius", [](Settings& s) -> float& { return s.detector.estimation.support_radius; })
            .unit("m")
            .range(0, 1)
            .description("ECSAD support (0: 5 x resolution, 20 mm)");
        b.bindEnum("confidence", &Settings::confidence,
                   {{"forest", Confidence::Forest}, {"curvature", Confidence::Curvature}})
            .description("trees voting edge (section 4) or the ECSAD curvature estimate (section 3)");
        b.bind("model_file", &Settings::model_file)
            .description("the random forest (smx eval ecsad-edges --write-model), for confidence: forest");
        b.bind<float>("min_confidence", [](Settings& s) -> float& { return s.detector.min_confidence; })
            .range(-1, 1000)
            .description("edge candidates above this (-1: half the trees, or 0.05 for the curvature)")
            .dynamic();
        b.bind<bool>("suppress", [](Settings& s) -> bool& { return s.detector.suppress; })
            .description("non-maximum suppression over the 20 closest edge points (section 5)");
        b.bind<int>("smoothing_neighbours", [](Settings& s) -> int& { return s.detector.smoothing_neighbours; })
            .range(0, 100)
            .description("confidences averaged over this many closest points");
    });
}

} // namespace

class EdgeDetectorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("3D edges with ECSAD (Jorgensen, Buch, Kraft, deliverable section 2.5): the descriptor at "
                      "every down-sampled point, edge confidence by a random forest or the ECSAD curvature, "
                      "smoothed over the ten closest points, thinned by non-maximum suppression (eq. 1-3)");
        m.input<msg::PointCloud>("cloud").description("the cloud (camera frame: normals turn toward the origin)");
        m.output<msg::EdgeCloud>("edges").description("the edge points with their directions and confidences");
        bindings().declare(m);
    }

    void onInit() override
    {
        edgesOut_.emplace(output<msg::EdgeCloud>("edges"));
        applyProperties(bindings(), settings_);
        settings_.detector.estimation.threads = 0; // ECSAD on every core
        useForest_ = settings_.confidence == Confidence::Forest;
        if (useForest_) {
            const std::string& file = settings_.model_file;
            try {
                forest_.load(file);
            } catch (const std::exception& e) {
                throw std::runtime_error("property model_file: " + std::string(e.what()));
            }
            log().info("forest of {} trees over {} features from {}", forest_.treeCount(), forest_.featureCount(), file);
        }
        input<msg::PointCloud>("cloud").onMessage([this](const msg::PointCloud& m) { process(m); });
    }

  private:
    void process(const msg::PointCloud& m)
    {
        perception::toPcl(m, rgba_);
        auto xyz = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
        for (const auto& p : rgba_.points)
            if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) xyz->push_back({p.x, p.y, p.z});
        applyDynamicProperties(bindings(), settings_); // min_confidence
        const DetectedEdges e = detectEdges(xyz, settings_.detector, useForest_ ? &forest_ : nullptr);
        msg::EdgeCloud out;
        out.header().stamp_ns(m.header().stamp_ns());
        out.header().frame_id(m.header().frame_id());
        out.cloud_seq(m.header().seq());
        for (size_t i = 0; i < e.points.size(); ++i) {
            out.xyz().insert(out.xyz().end(), {e.points[i].x, e.points[i].y, e.points[i].z});
            out.directions().insert(out.directions().end(), {e.directions[i].x(), e.directions[i].y(), e.directions[i].z()});
        }
        out.confidences(e.confidences);
        out.sampled_points(uint32_t(e.sampled));
        out.confidence(useForest_ ? "forest" : "curvature");
        out.suppressed(settings_.detector.suppress);
        out.seconds(e.seconds);
        edgesOut_->publish(out);
        setMetric("edges", std::to_string(e.points.size()));
        setMetric("last_ms", fmt::format("{:.0f}", 1000 * e.seconds));
        log().info("cloud #{}: {} edge points of {} down-sampled ({} finite) in {:.0f} ms", m.header().seq(),
                   e.points.size(), e.sampled, xyz->size(), 1000 * e.seconds);
    }

    std::optional<Output<msg::EdgeCloud>> edgesOut_;
    Settings settings_;
    EdgeForest forest_;
    bool useForest_ = true;
    pcl::PointCloud<pcl::PointXYZRGBA> rgba_;
};

} // namespace smx::ecsad

SMX_REGISTER_COMPONENT(smx::ecsad::EdgeDetectorComponent, "EdgeDetector")
