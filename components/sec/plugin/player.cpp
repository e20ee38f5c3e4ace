// DemonstrationPlayer: the demonstration generator's recordings (demonstrations.h) as SceneGraph
// streams, one frame per tick, the last frame of each recording marked; stands in for the segmented
// Kinect recordings of the paper (section 4).
#include "convert.h"

#include <smx/component.h>
#include <smx/sec/demonstrations.h>

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <random>

namespace smx::sec {

class DemonstrationPlayer : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Plays the generated manipulation demonstrations (8 manipulations x 5 actors x 3 versions, "
                      "pouring, chained sequences) as SceneGraph streams");
        m.output<msg::SceneGraph>("graphs").qos("smx_writer_deep").description(
            "one per frame; recording counts from 1, the last frame of each has last = true");
        m.enumeration("set", "training", {"training", "pouring", "chained"}).description("which recordings");
        m.property("seed", 1).range(0, 1e15).description("generator seed; also shuffles the order");
        m.property("noise", 1.0).range(0, 10).description("generator noise level (2: doubled)");
        m.property("shuffle", true).description("play the recordings in a random order (by seed)");
        m.property("recordings", 0).range(0, 100000).description("play at most this many (0: all)");
        m.property("rate_hz", 600.0).unit("Hz").range(1, 100000).description("frames per second");
        m.property("subscribers", 1)
            .range(0, 1000)
            .description("start playing once this many readers of graphs are matched (the topic is volatile)");
    }

    void onInit() override
    {
        out_.emplace(output<msg::SceneGraph>("graphs"));
        GeneratorParams p;
        p.seed = uint64_t(property<int64_t>("seed"));
        p.noise_level = property<double>("noise");
        const std::string set = property<std::string>("set");
        if (set == "chained") {
            for (const ChainedSequence& c : chainedSet(p.seed, p)) {
                std::string parts;
                for (const auto& [kind, range] : c.parts)
                    parts += (parts.empty() ? "" : ", ") + manipulationName(kind);
                recordings_.push_back({c.name + ": " + parts, c.frames});
            }
        } else {
            for (const Demonstration& d : set == "training" ? trainingSet(p.seed, p) : pouringSet(p.seed, p))
                recordings_.push_back(
                    {fmt::format("{} (actor {}, version {})", manipulationName(d.kind), d.actor, d.version), d.frames});
        }
        if (property<bool>("shuffle")) {
            std::mt19937 rng(uint32_t(p.seed));
            std::shuffle(recordings_.begin(), recordings_.end(), rng);
        }
        const auto most = size_t(property<int64_t>("recordings"));
        if (most > 0 && most < recordings_.size()) recordings_.resize(most);
        log().info("{} {} recordings, noise level {}", recordings_.size(), set, p.noise_level);
        minSubscribers_ = int(property<int64_t>("subscribers"));
        every(1.0 / property<double>("rate_hz"), [this] { tick(); });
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
            if (out_->subscribers() < minSubscribers_) return;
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
    int minSubscribers_ = 1;
};

} // namespace smx::sec

SMX_REGISTER_COMPONENT(smx::sec::DemonstrationPlayer, "DemonstrationPlayer")
