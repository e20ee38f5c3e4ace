// DemonstrationPlayer: the demonstration generator's recordings (smx/datasets/demonstrations.h) as SceneGraph
// streams, one frame per tick, the last frame of each recording marked; stands in for the segmented
// Kinect recordings of the paper (section 4).
#include "convert.h"

#include <smx/component.h>
#include <smx/datasets/demonstrations.h>

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <random>

namespace smx::sec {

using namespace smx::datasets;

namespace {

enum class RecordingSet { Training, Pouring, Chained };
const std::vector<std::pair<std::string, RecordingSet>> kRecordingSets = {
    {"training", RecordingSet::Training}, {"pouring", RecordingSet::Pouring}, {"chained", RecordingSet::Chained}};

// What the component's properties set: the generator's parameters (smx/datasets/demonstrations.h) and the plugin's
// own: which recordings, in which order, how many, how fast, for how many readers.
struct Settings
{
    GeneratorParams generator; // seed, noise_level
    RecordingSet set = RecordingSet::Training;
    bool shuffle = true;
    size_t recordings = 0; // 0: all
    double rate_hz = 600.0;
    int subscribers = 1;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bindEnum("set", &Settings::set, kRecordingSets).description("which recordings");
        b.bind<uint64_t>("seed", [](Settings& s) -> uint64_t& { return s.generator.seed; })
            .range(0, 1e15)
            .description("generator seed; also shuffles the order");
        b.bind<double>("noise", [](Settings& s) -> double& { return s.generator.noise_level; })
            .range(0, 10)
            .description("generator noise level (2: doubled)");
        b.bind("shuffle", &Settings::shuffle).description("play the recordings in a random order (by seed)");
        b.bind("recordings", &Settings::recordings).range(0, 100000).description("play at most this many (0: all)");
        b.bind("rate_hz", &Settings::rate_hz).unit("Hz").range(1, 100000).description("frames per second");
        b.bind("subscribers", &Settings::subscribers)
            .range(0, 1000)
            .description("start playing once this many readers of graphs are matched (the topic is volatile)");
    });
}

const std::string& setName(RecordingSet set)
{
    for (const auto& [name, s] : kRecordingSets)
        if (s == set) return name;
    throw std::logic_error("recording set without a name");
}

} // namespace

class DemonstrationPlayer : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Plays the generated manipulation demonstrations (8 manipulations x 5 actors x 3 versions, "
                      "pouring, chained sequences) as SceneGraph streams");
        m.output<msg::SceneGraph>("graphs").qos("smx_writer_deep").description(
            "one per frame; recording counts from 1, the last frame of each has last = true");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::SceneGraph>("graphs"));
        applyProperties(bindings(), settings_);
        const GeneratorParams& p = settings_.generator;
        if (settings_.set == RecordingSet::Chained) {
            for (const ChainedSequence& c : chainedSet(p.seed, p)) {
                std::string parts;
                for (const auto& [kind, range] : c.parts)
                    parts += (parts.empty() ? "" : ", ") + manipulationName(kind);
                recordings_.push_back({c.name + ": " + parts, c.frames});
            }
        } else {
            for (const Demonstration& d :
                 settings_.set == RecordingSet::Training ? trainingSet(p.seed, p) : pouringSet(p.seed, p))
                recordings_.push_back(
                    {fmt::format("{} (actor {}, version {})", manipulationName(d.kind), d.actor, d.version), d.frames});
        }
        if (settings_.shuffle) {
            std::mt19937 rng(uint32_t(p.seed));
            std::shuffle(recordings_.begin(), recordings_.end(), rng);
        }
        const size_t most = settings_.recordings;
        if (most > 0 && most < recordings_.size()) recordings_.resize(most);
        log().info("{} {} recordings, noise level {}", recordings_.size(), setName(settings_.set), p.noise_level);
        every(1.0 / settings_.rate_hz, [this] { tick(); });
    }

  private:
    struct Recording
    {
        std::string what;
        std::vector<SceneGraph> frames;
    };

    void tick()
    {
        if (!connected_ || current_ >= recordings_.size()) return;
        if (!started_) {
            if (out_->subscribers() < settings_.subscribers) return;
            started_ = true;
        }
        const Recording& r = recordings_[current_];
        if (frame_ == 0) log().info("recording {}: {}, {} frames", current_ + 1, r.what, r.frames.size());
        const bool last = frame_ + 1 == r.frames.size();
        msg::SceneGraph m = toMsg(r.frames[frame_], current_ + 1, last);
        out_->publish(m);
        if (++frame_ == r.frames.size()) {
            frame_ = 0;
            ++current_;
            setMetric("recordings_played", std::to_string(current_));
        }
    }

    void onConnect() override { connected_ = true; }
    void onDisconnect() override { connected_ = false; }

    std::optional<Output<msg::SceneGraph>> out_;
    std::vector<Recording> recordings_;
    size_t current_ = 0, frame_ = 0;
    bool connected_ = false, started_ = false;
    Settings settings_;
};

} // namespace smx::sec

SMX_REGISTER_COMPONENT(smx::sec::DemonstrationPlayer, "DemonstrationPlayer")
