// SecExtractor: scene graphs of a recording in, its event chain out (section 3.3), raw and de-noised
// (appendix A). The algorithms are smx_sec's (extract.h, denoise.h).
#include "convert.h"

#include <smx/component.h>
#include <smx/sec/denoise.h>
#include <smx/sec/extract.h>

#include <fmt/format.h>

#include <optional>

namespace smx::sec {

namespace {

// The plugin's own setting (the extraction and de-noising have none here).
struct Settings
{
    size_t max_frames = 100000;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("max_frames", &Settings::max_frames)
            .range(1, 1e9)
            .description("a recording longer than this is cut there (bounded memory), with a warning");
    });
}

} // namespace

class SecExtractor : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Semantic Event Chains from scene graphs (Aksoy, Tamosiunaite, Woergoetter, section 3.3): main "
                      "graphs, the chain of A/N/T relations, static rows removed, de-noised by appendix A");
        m.input<msg::SceneGraph>("graphs")
            .qos("smx_reader_deep")
            .description(
                "frames of recordings; a recording ends with last = true or when the next recording's frames start");
        m.output<msg::SecMatrix>("raw").description("the event chain of each recording (static rows removed)");
        m.output<msg::SecMatrix>("denoised").description("the same after appendix A's de-noising");
        bindings().declare(m);
    }

    void onInit() override
    {
        raw_.emplace(output<msg::SecMatrix>("raw"));
        denoised_.emplace(output<msg::SecMatrix>("denoised"));
        applyProperties(bindings(), settings_);
        input<msg::SceneGraph>("graphs").onMessage([this](const msg::SceneGraph& g) { onGraph(g); });
    }

  private:
    void onGraph(const msg::SceneGraph& m)
    {
        if (!frames_.empty() && m.recording() != recording_) finish("the next recording began");
        recording_ = m.recording();
        try {
            frames_.push_back(fromMsg(m));
        } catch (const std::invalid_argument& e) {
            ++badFrames_;
            setMetric("bad_frames", std::to_string(badFrames_));
            if (warnedRecording_ != recording_)
                log().warn("recording {} frame {}: {}: frame dropped", m.recording(), m.frame(), e.what());
            warnedRecording_ = recording_;
        }
        if (frames_.size() >= settings_.max_frames && !m.last()) {
            log().warn("recording {}: {} frames, max_frames reached: extracted so far", recording_, frames_.size());
            finish("max_frames");
        }
        if (m.last()) finish("");
    }

    void finish(const std::string& why)
    {
        if (frames_.empty()) return;
        const Sec raw = extractSec(frames_); // section 3.3
        const KeyFrameSegments segments = keyFrameSegments(frames_);
        const DenoiseResult d = denoise(raw, &segments); // appendix A
        msg::SecMatrix rawMsg = toMsg(raw, recording_, false), denoisedMsg = toMsg(d.sec, recording_, true);
        // The chain before it on these writers: a classifier takes the models learned up to that one.
        rawMsg.previous_recording(previous_);
        denoisedMsg.previous_recording(previous_);
        previous_ = recording_;
        raw_->publish(rawMsg);
        denoised_->publish(denoisedMsg);
        ++chains_;
        setMetric("chains", std::to_string(chains_));
        log().info(
            "recording {}: {} frames -> {} x {} raw, {} x {} de-noised{}{}", recording_, frames_.size(), raw.rowCount(),
            raw.columnCount(), d.sec.rowCount(), d.sec.columnCount(),
            d.roles ? fmt::format(" (manipulator {}, primary object {})", d.roles->manipulator, d.roles->primary_object)
                    : std::string(),
            why.empty() ? "" : "; " + why);
        frames_.clear();
    }

    std::optional<Output<msg::SecMatrix>> raw_, denoised_;
    std::vector<SceneGraph> frames_;
    uint64_t recording_ = 0, warnedRecording_ = 0, chains_ = 0, badFrames_ = 0;
    uint64_t previous_ = 0; // the recording of the chain published last
    Settings settings_;
};

} // namespace smx::sec

SMX_REGISTER_COMPONENT(smx::sec::SecExtractor, "SecExtractor")
