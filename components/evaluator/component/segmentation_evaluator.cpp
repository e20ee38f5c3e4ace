// SegmentationEvaluator: DDS plumbing around smx_evaluator (measures.h, report.h); no measures here.
#include <smx/component.h>
#include <smx/evaluator/measures.h>
#include <smx/evaluator/osd.h>
#include <smx/evaluator/report.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <deque>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

namespace smx::evaluator {

namespace {

enum class GroundTruthLabels { Plain, Osd };

// What the component's properties set: the plugin's own (the measures have no parameters).
struct Settings
{
    std::string output_dir = "eval_out";
    GroundTruthLabels ground_truth_labels = GroundTruthLabels::Plain;
    bool pictures_per_frame = false;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("output_dir", &Settings::output_dir).description("folder for report.json and the pictures (created)");
        b.bindEnum("ground_truth_labels", &Settings::ground_truth_labels,
                   {{"plain", GroundTruthLabels::Plain}, {"osd", GroundTruthLabels::Osd}})
            .description("plain: 0 background, every other label an object; osd: mOSD's (0 no depth, 1-9 the "
                         "table, 10k+j part j of object k), scored for the objects (label / 10) and the parts");
        b.bind("pictures_per_frame", &Settings::pictures_per_frame)
            .description("also segments_<frame>.png and ground_truth_<frame>.png per scored cloud (frame: its "
                         "header.frame_id, else its stamp)");
    });
}

}  // namespace

class SegmentationEvaluator : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Scores segment labels against the ground truth (LCCP paper, appendix B: WOv, tp, fp, fn, "
                      "F_os, F_us) and the verified object after each push (push paper, Fig. 6: coverage, "
                      "false-positive ratio); writes report.json and PNG pictures to output_dir");
        m.input<msg::LabeledPointCloud>("ground_truth").description("ground-truth object id per point, 0 = background");
        m.input<msg::LabeledPointCloud>("labels").description("segment label per point from the segmenter, 0 = none");
        m.input<msg::VerifiedObject>("verified")
            .optional()
            .description("verified object; point_indices index the ground-truth cloud of its stamp");
        m.input<msg::SegmentGraph>("segments")
            .optional()
            .description("the segmenter's segment graph: its stage times go into report.json's frames (by stamp)");
        bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(bindings(), settings_);
        writer_.emplace(settings_.output_dir); // throws naming the folder if it cannot be made
        osd_ = settings_.ground_truth_labels == GroundTruthLabels::Osd;
        // Pairing by stamp, never by arrival: labels are scored against the ground truth of their
        // cloud's stamp (the simulator stamps a frame's cloud and ground truth alike, LCCP keeps the
        // cloud's stamp), a verified object against the ground truth of the cloud its point indices
        // refer to (its stamp), or the first later one if that one was lost (the scene after the push
        // settled). What waits for its ground truth is kept until it comes.
        const std::string gtTopic = input<msg::LabeledPointCloud>("ground_truth").topic();
        const std::string labelsTopic = input<msg::LabeledPointCloud>("labels").topic();
        if (cloudViewsOn()) {
            // Views: of each cloud only its colours and labels are copied (the ground truth's labels
            // without the points that have no position), not its 3.7 MB of coordinates.
            input<msg::LabeledPointCloud>("ground_truth").onView([this, gtTopic](const CloudView& v) {
                Truth t{kept(v), {}};
                t.labels = t.cloud.labels;
                for (size_t k = 0; k < t.labels.size(); ++k) {
                    // withoutInvalidPoints on the view's coordinates (see groundTruthLabels).
                    const float* q = v.xyz + 3 * k;
                    if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) t.labels[k] = 0;
                }
                countCloudCopy(gtTopic, "evaluator: view -> colours and labels", v.points(), v.header->stamp_ns());
                if (v.intact()) onGroundTruth(std::move(t));
            });
            input<msg::LabeledPointCloud>("labels").onView([this, labelsTopic](const CloudView& v) {
                Kept k = kept(v);
                countCloudCopy(labelsTopic, "evaluator: view -> colours and labels", v.points(), v.header->stamp_ns());
                if (!v.intact()) return;
                pendingLabels_ = std::move(k);
                pairLabels();
            });
        } else {
            // The copying path ($SMX_CLOUD_VIEWS=off): the port's messages.
            input<msg::LabeledPointCloud>("ground_truth").onMessage([this, gtTopic](const msg::LabeledPointCloud& m) {
                onGroundTruth(Truth{kept(m), groundTruthLabels(m)});
                countCloudCopy(gtTopic, "evaluator: message -> colours and labels", m.labels().size(), m.header().stamp_ns());
            });
            input<msg::LabeledPointCloud>("labels").onMessage([this, labelsTopic](const msg::LabeledPointCloud& m) {
                pendingLabels_ = kept(m);
                countCloudCopy(labelsTopic, "evaluator: message -> colours and labels", m.labels().size(), m.header().stamp_ns());
                pairLabels();
            });
        }
        input<msg::SegmentGraph>("segments").onMessage([this](const msg::SegmentGraph& g) { onSegments(g); });
        input<msg::VerifiedObject>("verified").onMessage([this](const msg::VerifiedObject& m) {
            pendingVerified_.push_back(m);
            if (pendingVerified_.size() > 16) pendingVerified_.pop_front();
            pairVerified();
        });
        setMetric("evaluations", "0");
    }

  private:
    // What is kept of a labeled cloud: its header, size, colours and labels (not its coordinates).
    struct Kept
    {
        msg::Header header;
        uint32_t width = 0, height = 0;
        std::vector<uint8_t> rgb;
        Labels labels;
    };
    struct Truth
    {
        Kept cloud;
        Labels labels;  // with invalid points set to 0
    };

    static Kept kept(const msg::LabeledPointCloud& m) { return Kept{m.header(), m.width(), m.height(), m.rgb(), m.labels()}; }
    static Kept kept(const CloudView& v)
    {
        const size_t n = v.points();
        return Kept{*v.header, v.width, v.height, std::vector<uint8_t>(v.rgb, v.rgb + 3 * n),
                    Labels(v.labels, v.labels + n)};
    }

    void onGroundTruth(Truth t)
    {
        truths_.push_back(std::move(t));
        if (truths_.size() > kTruths) truths_.pop_front();
        pairLabels();
        pairVerified();
    }

    // The ground truth of that stamp, or (laterToo) the earliest stamped after it; nullptr if none came.
    const Truth* truthAt(int64_t stamp, bool laterToo) const
    {
        const Truth* best = nullptr;
        for (const Truth& t : truths_) {
            const int64_t ts = t.cloud.header.stamp_ns();
            if (ts == stamp) return &t;
            if (laterToo && ts > stamp && (!best || ts < best->cloud.header.stamp_ns())) best = &t;
        }
        return best;
    }

    bool laterTruthCame(int64_t stamp) const
    {
        for (const Truth& t : truths_)
            if (t.cloud.header.stamp_ns() > stamp) return true;
        return false;
    }

    void pairLabels()
    {
        if (!pendingLabels_) return;
        const int64_t stamp = pendingLabels_->header.stamp_ns();
        if (const Truth* t = truthAt(stamp, false)) {
            labels_ = std::move(*pendingLabels_);
            pendingLabels_.reset();
            evaluateSegments(*t);
        } else if (laterTruthCame(stamp)) {
            log().warn("segment labels of the cloud of stamp {}: no ground truth of that stamp came (a later one did); "
                       "not scored",
                       stamp);
            pendingLabels_.reset();
        }
    }

    void pairVerified()
    {
        for (auto it = pendingVerified_.begin(); it != pendingVerified_.end();) {
            if (const Truth* t = truthAt(it->header().stamp_ns(), true)) {
                if (t->cloud.header.stamp_ns() != it->header().stamp_ns())
                    log().info("verified object {}: no ground truth of its stamp {} came; scored against the later one "
                               "of stamp {} (the scene after the push)",
                               it->object_id(), it->header().stamp_ns(), t->cloud.header.stamp_ns());
                evaluatePush(*it, *t);
                it = pendingVerified_.erase(it);
            } else {
                ++it;
            }
        }
    }

    // Stage times by stamp, whichever of the graph and the labels comes first.
    void onSegments(const msg::SegmentGraph& g)
    {
        nlohmann::json t = {{"ground_ms", g.ground_ms()},
                            {"supervoxel_ms", g.supervoxel_ms()},
                            {"lccp_ms", g.lccp_ms()},
                            {"total_ms", g.ground_ms() + g.supervoxel_ms() + g.lccp_ms()}};
        for (nlohmann::json& f : frames_) {
            if (f["stamp_ns"] == g.header().stamp_ns()) {
                f["time"] = std::move(t);
                writeReport();
                return;
            }
        }
        times_[g.header().stamp_ns()] = std::move(t);
        if (times_.size() > 64) times_.erase(times_.begin());
    }

    // A file name for a frame: its frame_id (PcdProvider's frame_id_from_file: the file's name, without
    // the extension here), else its stamp; anything but [A-Za-z0-9._-] becomes '_'.
    static std::string frameName(const Kept& m)
    {
        std::string f = std::filesystem::path(m.header.frame_id()).stem().string();
        if (f.empty()) f = std::to_string(m.header.stamp_ns());
        for (char& c : f)
            if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
        return f;
    }

    // Points without a position (missing depth) are background: no segmenter can label them.
    Labels groundTruthLabels(const msg::LabeledPointCloud& m)
    {
        try {
            return withoutInvalidPoints(m.labels(), m.xyz());
        } catch (const std::invalid_argument& e) {
            log().warn("ground truth {}: {}; its labels are used as they are", m.header().seq(), e.what());
            return m.labels();
        }
    }

    void evaluateSegments(const Truth& truth)
    {
        const Labels& gtLabels = truth.labels;
        if (gtLabels.size() != labels_->labels.size()) {
            log().warn("segment labels of {} points and ground truth of {} points differ in size; not scored",
                       labels_->labels.size(), gtLabels.size());
            return;
        }
        truthSeq_ = truth.cloud.header.seq();
        // Table I of the LCCP paper scores mOSD twice: objects (label / 10) and parts (every label).
        segmentation_ = evaluateSegmentation(osd_ ? osdObjects(gtLabels) : gtLabels, labels_->labels);
        std::optional<SegmentationScores> parts;
        if (osd_) parts = evaluateSegmentation(osdParts(gtLabels), labels_->labels);
        const SegmentationScores& s = *segmentation_;
        ++evaluations_;
        const std::string frame = frameName(*labels_);
        log().info("{}segments {} vs {} objects: WOv {:.3f}, fp {:.3f}, fn {:.3f}, F_os {:.3f}, F_us {:.3f}{}; {}",
                   osd_ || settings_.pictures_per_frame ? frame + ": " : "", s.segment_count, s.gt_region_count,
                   s.wov, s.fp, s.fn, s.f_os, s.f_us,
                   parts ? fmt::format("; {} parts: WOv {:.3f}, fp {:.3f}", parts->gt_region_count, parts->wov,
                                       parts->fp)
                         : "",
                   (writer_->dir() / "segments.png").string());
        nlohmann::json record = {{"frame", frame},
                                 {"stamp_ns", labels_->header.stamp_ns()},
                                 {"labels_seq", labels_->header.seq()},
                                 {"objects", toJson(s)}};
        if (parts) record["parts"] = toJson(*parts);
        if (auto t = times_.find(labels_->header.stamp_ns()); t != times_.end()) {
            record["time"] = std::move(t->second);
            times_.erase(t);
        }
        frames_.push_back(std::move(record));
        setMetric("evaluations", std::to_string(evaluations_));
        setMetric("wov", fmt::format("{:.4f}", s.wov));
        setMetric("tp", fmt::format("{:.4f}", s.tp));
        setMetric("fp", fmt::format("{:.4f}", s.fp));
        setMetric("fn", fmt::format("{:.4f}", s.fn));
        setMetric("f_os", fmt::format("{:.4f}", s.f_os));
        setMetric("f_us", fmt::format("{:.4f}", s.f_us));
        tryWrite([&] {
            const uint32_t w = labels_->width, h = labels_->height;
            if (size_t(w) * h == 0) return;
            writer_->writeImage("input.png", colourImage(w, h, labels_->rgb));
            writer_->writeImage("segments.png", labelImage(w, h, labels_->labels));
            writer_->writeImage("ground_truth.png", labelImage(w, h, gtLabels));
            if (!settings_.pictures_per_frame) return;
            writer_->writeImage("segments_" + frame + ".png", labelImage(w, h, labels_->labels));
            writer_->writeImage("ground_truth_" + frame + ".png", labelImage(w, h, gtLabels));
        });
        writeReport();
    }

    void evaluatePush(const msg::VerifiedObject& m, const Truth& truth)
    {
        const Labels& gtLabels = truth.labels;
        PushRecord rec;
        rec.object_id = m.object_id();
        rec.hypothesis_id = m.hypothesis_id();
        rec.pushes = m.pushes();
        rec.verified = m.verified();
        try {
            rec.scores = evaluateVerifiedObject(gtLabels, m.point_indices());
        } catch (const std::out_of_range& e) {
            log().warn("verified object {} not scored: {}", m.object_id(), e.what());
            return;
        }
        pushes_[{rec.object_id, rec.pushes}] = rec;
        const std::string picture = fmt::format("verified_{}_push{}.png", rec.object_id, rec.pushes);
        log().info("object {} after {} pushes: coverage {:.3f}, false positives {:.3f} (ground-truth object {}); {}",
                   rec.object_id, rec.pushes, rec.scores.coverage, rec.scores.false_positive_ratio,
                   rec.scores.matched_gt_label, (writer_->dir() / picture).string());
        setMetric("pushes", std::to_string(rec.pushes));
        setMetric("coverage", fmt::format("{:.4f}", rec.scores.coverage));
        setMetric("false_positive_ratio", fmt::format("{:.4f}", rec.scores.false_positive_ratio));
        tryWrite([&] {
            const uint32_t w = truth.cloud.width, h = truth.cloud.height;
            if (size_t(w) * h == 0) return;
            writer_->writeImage(
                picture,
                verifiedOverlay(w, h, truth.cloud.rgb, gtLabels, m.point_indices(), rec.scores.matched_gt_label));
        });
        writeReport();
    }

    void writeReport()
    {
        nlohmann::json j;
        j["ground_truth_seq"] = truthSeq_;
        j["labels_seq"] = labels_ ? labels_->header.seq() : 0;
        j["segmentation"] = segmentation_ ? toJson(*segmentation_) : nlohmann::json();
        j["pushes"] = nlohmann::json::array();
        std::vector<PushRecord> records;
        for (const auto& [key, rec] : pushes_) {
            j["pushes"].push_back(toJson(rec));
            records.push_back(rec);
        }
        j["push_curve"] = toJson(pushCurve(records));
        j["ground_truth_labels"] = osd_ ? "osd" : "plain";
        j["frames"] = frames_;  // every scored cloud, in the order scored
        tryWrite([&] { writer_->writeJson("report.json", j); });
    }

    template <class F> void tryWrite(F&& f)
    {
        try {
            f();
        } catch (const std::exception& e) {
            log().error("{}", e.what());
        }
    }

    std::optional<ReportWriter> writer_;
    static constexpr size_t kTruths = 6;  // ground truths kept for what names them (6 VGA frames: 35 MB)
    std::deque<Truth> truths_;
    std::optional<Kept> labels_, pendingLabels_;  // the labels scored last, those waiting
    std::deque<msg::VerifiedObject> pendingVerified_;               // waiting for their ground truth
    uint64_t truthSeq_ = 0;                                         // of the ground truth scored last
    std::optional<SegmentationScores> segmentation_;
    std::map<std::pair<uint32_t, uint32_t>, PushRecord> pushes_; // (object id, pushes) -> scores
    int64_t evaluations_ = 0;
    Settings settings_;
    bool osd_ = false;  // ground_truth_labels: osd
    nlohmann::json frames_ = nlohmann::json::array();
    std::map<int64_t, nlohmann::json> times_;  // stage times of graphs whose labels were not scored yet
};

} // namespace smx::evaluator

SMX_REGISTER_COMPONENT(smx::evaluator::SegmentationEvaluator, "SegmentationEvaluator")
