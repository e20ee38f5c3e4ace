// SegmentationEvaluator: DDS plumbing around smx_evaluation (measures.h, report.h); no measures here.
#include <smx/component.h>
#include <smx/evaluation/measures.h>
#include <smx/evaluation/report.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <map>
#include <optional>
#include <utility>

namespace smx::evaluation {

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
            .description("verified object; point_indices index the latest ground-truth cloud");
        m.property("output_dir", "eval_out").description("folder for report.json and the pictures (created)");
    }

    void onInit() override
    {
        writer_.emplace(property<std::string>("output_dir")); // throws naming the folder if it cannot be made
        input<msg::LabeledPointCloud>("ground_truth").onMessage([this](const msg::LabeledPointCloud& m) {
            groundTruth_ = m;
            setGroundTruthLabels(m);
            if (labels_ && !labelsEvaluated_) evaluateSegments();
        });
        input<msg::LabeledPointCloud>("labels").onMessage([this](const msg::LabeledPointCloud& m) {
            labels_ = m;
            labelsEvaluated_ = false;
            evaluateSegments();
        });
        input<msg::VerifiedObject>("verified").onMessage([this](const msg::VerifiedObject& m) { evaluatePush(m); });
        setMetric("evaluations", "0");
    }

  private:
    // Points without a position (missing depth) are background: no segmenter can label them.
    void setGroundTruthLabels(const msg::LabeledPointCloud& m)
    {
        try {
            gtLabels_ = withoutInvalidPoints(m.labels(), m.xyz());
        } catch (const std::invalid_argument& e) {
            log().warn("ground truth {}: {}; its labels are used as they are", m.header().seq(), e.what());
            gtLabels_ = m.labels();
        }
    }

    void evaluateSegments()
    {
        if (!groundTruth_ || !labels_) return;
        if (gtLabels_.size() != labels_->labels().size()) {
            log().warn("segment labels of {} points and ground truth of {} points differ in size; waiting for a match",
                       labels_->labels().size(), gtLabels_.size());
            return;
        }
        labelsEvaluated_ = true;
        segmentation_ = evaluateSegmentation(gtLabels_, labels_->labels());
        const SegmentationScores& s = *segmentation_;
        ++evaluations_;
        log().info("segments {} vs {} objects: WOv {:.3f}, fp {:.3f}, fn {:.3f}, F_os {:.3f}, F_us {:.3f}; {}",
                   s.segment_count, s.gt_region_count, s.wov, s.fp, s.fn, s.f_os, s.f_us,
                   (writer_->dir() / "segments.png").string());
        setMetric("evaluations", std::to_string(evaluations_));
        setMetric("wov", fmt::format("{:.4f}", s.wov));
        setMetric("tp", fmt::format("{:.4f}", s.tp));
        setMetric("fp", fmt::format("{:.4f}", s.fp));
        setMetric("fn", fmt::format("{:.4f}", s.fn));
        setMetric("f_os", fmt::format("{:.4f}", s.f_os));
        setMetric("f_us", fmt::format("{:.4f}", s.f_us));
        tryWrite([&] {
            const uint32_t w = labels_->width(), h = labels_->height();
            if (size_t(w) * h == 0) return;
            writer_->writeImage("input.png", colourImage(w, h, labels_->rgb()));
            writer_->writeImage("segments.png", labelImage(w, h, labels_->labels()));
            writer_->writeImage("ground_truth.png", labelImage(w, h, gtLabels_));
        });
        writeReport();
    }

    void evaluatePush(const msg::VerifiedObject& m)
    {
        if (!groundTruth_) {
            log().warn("verified object {} arrived before any ground truth; not scored", m.object_id());
            return;
        }
        PushRecord rec;
        rec.object_id = m.object_id();
        rec.hypothesis_id = m.hypothesis_id();
        rec.pushes = m.pushes();
        rec.verified = m.verified();
        try {
            rec.scores = evaluateVerifiedObject(gtLabels_, m.point_indices());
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
            const uint32_t w = groundTruth_->width(), h = groundTruth_->height();
            if (size_t(w) * h == 0) return;
            writer_->writeImage(
                picture,
                verifiedOverlay(w, h, groundTruth_->rgb(), gtLabels_, m.point_indices(), rec.scores.matched_gt_label));
        });
        writeReport();
    }

    void writeReport()
    {
        nlohmann::json j;
        j["ground_truth_seq"] = groundTruth_ ? groundTruth_->header().seq() : 0;
        j["labels_seq"] = labels_ ? labels_->header().seq() : 0;
        j["segmentation"] = segmentation_ ? toJson(*segmentation_) : nlohmann::json();
        j["pushes"] = nlohmann::json::array();
        std::vector<PushRecord> records;
        for (const auto& [key, rec] : pushes_) {
            j["pushes"].push_back(toJson(rec));
            records.push_back(rec);
        }
        j["push_curve"] = toJson(pushCurve(records));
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
    std::optional<msg::LabeledPointCloud> groundTruth_, labels_;
    Labels gtLabels_; // groundTruth_'s labels with invalid points set to 0
    bool labelsEvaluated_ = false;
    std::optional<SegmentationScores> segmentation_;
    std::map<std::pair<uint32_t, uint32_t>, PushRecord> pushes_; // (object id, pushes) -> scores
    int64_t evaluations_ = 0;
};

} // namespace smx::evaluation

SMX_REGISTER_COMPONENT(smx::evaluation::SegmentationEvaluator, "SegmentationEvaluator")
