// SegmentationPictures: writes the input colours and the segment labels of every labeled cloud as
// PNG pictures (for recorded clouds, which have no ground truth to score against).
#include <smx/component.h>
#include <smx/evaluator/report.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <map>

namespace smx::evaluator {

namespace {

// What the component's properties set: the plugin's own.
struct Settings
{
    std::string output_dir = "eval_out/pictures";
    size_t min_segment_points = 2000;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("output_dir", &Settings::output_dir).description("folder for the pictures (created)");
        b.bind("min_segment_points", &Settings::min_segment_points)
            .range(0, 1e9)
            .description("segments this large are counted in the log");
    });
}

}  // namespace

class SegmentationPictures : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Writes <n>_input.png and <n>_segments.png for every labeled cloud (no ground truth needed)");
        m.input<msg::LabeledPointCloud>("labels").description("segment label per point, 0 = none");
        bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(bindings(), settings_);
        writer_.emplace(settings_.output_dir);  // throws naming the folder if it cannot be made
        input<msg::LabeledPointCloud>("labels").onMessage([this](const msg::LabeledPointCloud& m) { write(m); });
    }

  private:
    void write(const msg::LabeledPointCloud& m)
    {
        const uint32_t w = m.width(), h = m.height();
        ++count_;
        const auto input = writer_->writeImage(fmt::format("{:04}_input.png", count_), colourImage(w, h, m.rgb()));
        const auto segments =
            writer_->writeImage(fmt::format("{:04}_segments.png", count_), labelImage(w, h, m.labels()));
        std::map<uint32_t, size_t> sizes;
        for (uint32_t l : m.labels()) {
            if (l != 0) ++sizes[l];
        }
        size_t large = 0;
        for (const auto& [label, n] : sizes) large += n >= settings_.min_segment_points;
        log().info("cloud #{}: {} segments, {} of them with at least {} points; pictures {} and {}", m.header().seq(),
                   sizes.size(), large, settings_.min_segment_points, input.string(), segments.string());
        setMetric("segments", std::to_string(sizes.size()));
        setMetric("large_segments", std::to_string(large));
    }

    std::optional<ReportWriter> writer_;
    Settings settings_;
    int count_ = 0;
};

}  // namespace smx::evaluator

SMX_REGISTER_COMPONENT(smx::evaluator::SegmentationPictures, "SegmentationPictures")
