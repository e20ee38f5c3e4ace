// ObjectRecognizer: multi-view object instance recognition (Mustafa et al., sections III and V) behind
// ports: the views of a shot gathered, each one's object cut out and its textlets found, merged, the
// signature classified by the model's forest, then the pose from the nearest training instance. Every
// view's state (ok, missing, no object, no checker) is in the result; none of them stops the component.
#include <smx/component.h>

#include <smx/perception/eigen.h>
#include <smx/msg/types.h>
#include <smx/multiview/instance_pose.h>
#include <smx/multiview/model.h>
#include <smx/multiview/recognizer.h>
#include <smx/pairing.h>

#include "camera_view.h"

#include <fmt/format.h>

#include <array>
#include <chrono>
#include <map>
#include <optional>

namespace smx::multiview {

namespace {

// What the component's properties set: the recognition's parameters (recognizer.h) and the plugin's own:
// the model, the views of a shot and how long to wait for them and the truth, the unknown threshold.
struct Settings
{
    RecognitionParams recognition; // workspace_radius
    std::string model_file = SMX_MULTIVIEW_MODEL;
    int views = 3;
    double min_confidence = 0.25; // section III-H: "0.25"
    double view_timeout = 3.0;    // s
    double truth_wait_s = 3.0;
    bool require_calibration = true;
    bool pose = true;
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind("model_file", &Settings::model_file)
            .description("the trained model: objects, forest, training instances (smx eval multiview --write-model; "
                         "the default is made by the build)");
        b.bind("views", &Settings::views).range(1, 3).description("views a shot has: view0 .. view<N-1>");
        b.bind("min_confidence", &Settings::min_confidence)
            .range(0, 1)
            .description("below this vote ratio the object is unknown (section III-H: 0.25)")
            .dynamic();
        b.bind("view_timeout", &Settings::view_timeout)
            .unit("s")
            .range(0.01, 60)
            .description("a shot is recognized without the views that have not come this long after its first");
        b.bind("truth_wait_s", &Settings::truth_wait_s)
            .unit("s")
            .range(0.01, 600)
            .description("with truth wired, a shot waits this long for the truth of its stamp (then it goes "
                         "without, logged)");
        b.bind("require_calibration", &Settings::require_calibration)
            .description("a view whose colours are not calibrated is reported 'no checker'");
        b.bind("pose", &Settings::pose).description("estimate the pose after recognition (section V)");
        b.bind<float>("workspace_radius", [](Settings& s) -> float& { return s.recognition.workspace_radius; })
            .unit("m")
            .range(0.01, 5)
            .description("the object is the cluster nearest the workspace centre, within this");
    });
}

} // namespace

class ObjectRecognizerComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Multi-view object instance recognition (Mustafa et al., deliverable section 2.6): per view the "
                      "table's RANSAC plane removed and the object's Euclidean cluster cut out, its textlets merged "
                      "from every view by the cameras' poses, the relation histograms classified by a random forest "
                      "(confidence: the vote ratio), then the pose of the nearest training instance (pre-rejective "
                      "RANSAC, ICP)");
        m.input<msg::CameraView>("view0").description("the first camera's view (calibrated by a ColorCalibrator)");
        m.input<msg::CameraView>("view1").optional().description("the second camera's view (with views >= 2)");
        m.input<msg::CameraView>("view2").optional().description("the third camera's view (with views = 3)");
        m.input<msg::ObjectPose>("truth").optional().description(
            "the shot's true object and pose (a simulator's), stamped as its views: each result then says whether it "
            "is right (a shot waits for the truth of its stamp while the input has a writer)");
        m.output<msg::ObjectRecognition>("recognition").description("one per shot: the object, its confidence, the views' states, the pose");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::ObjectRecognition>("recognition"));
        applyProperties(bindings(), settings_);
        settings_.recognition.calibrate = false; // the ColorCalibrators did it
        const std::string& file = settings_.model_file;
        try {
            model_ = loadModel(file);
        } catch (const std::exception& e) {
            throw std::runtime_error("property model_file: " + std::string(e.what()));
        }
        log().info("model {}: {} objects, {} trees over {} {} features, {} instances for the pose ({})", file, model_.objects.size(),
                   model_.forest.treeCount(), model_.forest.featureCount(), cueName(model_.cue), model_.instances.size(),
                   model_.provenance);
        for (int k = 0; k < settings_.views; ++k) {
            auto port = input<msg::CameraView>("view" + std::to_string(k));
            topics_[size_t(k)] = port.topic();
            port.onMessage([this, k](const msg::CameraView& v) { arrived(size_t(k), v); });
        }
        Truths::Options o;
        o.timeout_s = settings_.truth_wait_s;
        truths_ = Truths(o);
        input<msg::ObjectPose>("truth").onMessage([this](const msg::ObjectPose& t) {
            truths_.addB(t.header().stamp_ns(), t);
            recognizeReady();
        });
        every(0.05, [this] {
            expire();
            recognizeReady();
        });
    }

  private:
    struct Shot
    {
        std::array<std::optional<msg::CameraView>, 3> views;
        std::chrono::steady_clock::time_point first;
        uint64_t shot = 0;
    };

    void arrived(size_t k, const msg::CameraView& v)
    {
        Shot& s = pending_[v.header().stamp_ns()];
        if (!s.shot) s.first = std::chrono::steady_clock::now(), s.shot = v.shot();
        if (s.views[k]) log().warn("shot {}: a second view on {}; the first kept", v.shot(), topics_[k]);
        else s.views[k] = v;
        int have = 0;
        for (int i = 0; i < settings_.views; ++i)
            have += s.views[size_t(i)].has_value();
        if (have == settings_.views) {
            const int64_t stamp = v.header().stamp_ns();
            // Older shots still waiting will not complete now: their missing views are late.
            while (!pending_.empty() && pending_.begin()->first < stamp) finish(pending_.begin());
            finish(pending_.find(stamp));
        }
    }

    void expire()
    {
        const auto now = std::chrono::steady_clock::now();
        while (!pending_.empty() &&
               std::chrono::duration<double>(now - pending_.begin()->second.first).count() > settings_.view_timeout)
            finish(pending_.begin());
    }

    // A shot whose views are in (or late) waits for the truth of its stamp, when truth has a writer.
    void finish(std::map<int64_t, Shot>::iterator it)
    {
        truths_.addA(it->first, std::move(it->second), steadySeconds());
        pending_.erase(it);
        recognizeReady();
    }


    // Shots with the truth of their stamp, in stamp order; never the truth that happened to be there.
    void recognizeReady()
    {
        const bool wait = input<msg::ObjectPose>("truth").publishers() > 0;
        for (Truths::Result& r : truths_.poll(steadySeconds(), wait)) {
            if (wait && !r.b && !truthLogged_)
                log().warn("shot #{} (stamp {}): no truth of its stamp on {} ({}); recognized without (said once)",
                           r.a.shot, r.key, input<msg::ObjectPose>("truth").topic(), Truths::explain(r));
            truthLogged_ = truthLogged_ || (wait && !r.b);
            recognize(r.a, r.key, r.b ? &*r.b : nullptr);
        }
    }

    void recognize(const Shot& s, int64_t stamp, const msg::ObjectPose* truth)
    {
        const auto t0 = std::chrono::steady_clock::now();
        msg::ObjectRecognition r;
        r.header().stamp_ns(stamp);
        r.header().frame_id("world");
        r.shot(s.shot);
        r.object_id(-1);
        r.truth_id(-1);
        r.pose_error(-1);
        std::vector<ViewTextlets> parts;
        for (int k = 0; k < settings_.views; ++k) {
            const auto& v = s.views[size_t(k)];
            ViewTextlets part;
            if (!v) {
                part.report.state = ViewState::Missing;
                part.report.message =
                    fmt::format("view {}: no view on {} within {} s", k, topics_[size_t(k)], settings_.view_timeout);
            } else {
                try {
                    checkView(*v);
                    ViewInput in;
                    in.points = viewPoints(*v);
                    in.camera_pose = cameraPose(*v);
                    part = describeView(in, size_t(k), settings_.recognition);
                    if (part.report.state == ViewState::Ok && settings_.require_calibration &&
                        v->calibration() != "calibrated") {
                        part.report.state = ViewState::NoChecker;
                        part.report.message = fmt::format("view {} ({}): colours not calibrated ({}); used as seen", k, v->camera(), v->calibration());
                    }
                } catch (const std::invalid_argument& e) {
                    part = ViewTextlets{};
                    part.report.state = ViewState::Missing;
                    part.report.message = fmt::format("view {}: malformed view on {} ({})", k, topics_[size_t(k)], e.what());
                }
            }
            r.view_states().push_back(viewStateName(part.report.state));
            r.view_messages().push_back(part.report.message);
            parts.push_back(std::move(part));
        }
        const Description d = mergeViews(parts, settings_.recognition); // section III-A: "combined in the 3D space"
        r.textlets(uint32_t(d.textlets.size()));
        if (!d.ok) {
            r.state("no object");
            r.message(d.error);
        } else {
            const Prediction p = model_.forest.predict(d.signature.features(model_.cue)); // eq. 9
            for (const auto& [label, votes] : p.ranked)
                r.ranked_ids().push_back(label), r.ranked_votes().push_back(votes);
            r.confidence(p.confidence);
            applyDynamicProperties(bindings(), settings_); // min_confidence
            const double minConfidence = settings_.min_confidence;
            if (p.label < 0 || p.confidence < minConfidence) {
                r.state("unknown");
                r.message(fmt::format("confidence {:.2f} below {:.2f} (best '{}')", p.confidence, minConfidence,
                                      p.label >= 0 ? model_.objects[size_t(p.label)] : std::string("none")));
            } else {
                r.state("recognized");
                r.object_id(p.label);
                r.object_name(model_.objects[size_t(p.label)]);
            }
        }
        r.recognition_seconds(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        std::optional<Eigen::Isometry3f> posedObject; // object -> world
        if (settings_.pose && r.object_id() >= 0) {
            const InstancePose ip = estimateInstancePose(model_.instances, int(r.object_id()), d); // section V
            r.pose_seconds(ip.seconds);
            if (ip.ok) {
                r.posed(true);
                posedObject = ip.pose * model_.instances[size_t(ip.instance)].object_pose;
                r.object_pose(perception::toMsg(posedObject->cast<double>()));
                r.pose_inliers(ip.inlier_fraction);
            } else {
                r.message("pose: " + ip.error);
            }
        }
        std::string verdict;
        if (truth) {
            const msg::ObjectPose& t = *truth;
            r.truth_id(int32_t(t.object_id()));
            r.correct(r.object_id() == r.truth_id());
            verdict = r.correct() ? " - right" : fmt::format(" - WRONG: it was '{}' ({})", size_t(t.object_id()) < model_.objects.size() ? model_.objects[t.object_id()] : "?", t.object_id());
            if (posedObject && r.correct() && size_t(r.object_id()) < model_.centres.size()) {
                // The object's centre (of its bounding box: where its symmetries keep it) where each pose puts it.
                const Eigen::Vector3f c = model_.centres[size_t(r.object_id())];
                r.pose_error((*posedObject * c - perception::toEigen(t.placement()).cast<float>() * c).norm());
                verdict += fmt::format(", pose {:.1f} mm off", 1000 * r.pose_error());
            }
            setMetric("right", std::to_string(right_ += r.correct()));
        }
        out_->publish(r);
        count(r.state());
        std::string states;
        for (size_t k = 0; k < r.view_states().size(); ++k)
            states += (k ? "/" : "") + r.view_states()[k];
        const std::string what = r.object_id() >= 0 ? fmt::format("'{}' ({}), confidence {:.2f}", r.object_name(), r.object_id(), r.confidence())
                                                    : r.message();
        const std::string pose = r.posed() ? fmt::format("; pose ({:.3f}, {:.3f}, {:.3f}) m, {:.0f} % fitting, {:.0f} ms", r.object_pose().position().x(),
                                                         r.object_pose().position().y(), r.object_pose().position().z(), 100 * r.pose_inliers(), 1000 * r.pose_seconds())
                                           : std::string();
        if (r.state() == "recognized")
            log().info("shot #{}: {} {}; views {}, {} textlets, {:.0f} ms{}{}", r.shot(), r.state(), what, states, r.textlets(),
                       1000 * r.recognition_seconds(), pose, verdict);
        else
            log().warn("shot #{}: {}: {}; views {}{}", r.shot(), r.state(), what, states, verdict);
        if (r.state() != "no object") // its message holds the views' already
            for (size_t k = 0; k < r.view_messages().size(); ++k)
                if (!r.view_messages()[k].empty()) log().warn("shot #{}: {}", r.shot(), r.view_messages()[k]);
    }

    void count(const std::string& state)
    {
        const uint64_t n = ++counts_[state];
        setMetric(state == "no object" ? "no_object" : state, std::to_string(n));
    }

    std::optional<Output<msg::ObjectRecognition>> out_;
    RecognitionModel model_;
    Settings settings_;
    std::array<std::string, 3> topics_;
    std::map<int64_t, Shot> pending_;
    std::map<std::string, uint64_t> counts_;
    using Truths = Pairing<Shot, msg::ObjectPose>;
    Truths truths_; // shots waiting for the truth of their stamp, and the truths
    bool truthLogged_ = false;
    uint64_t right_ = 0;
};

} // namespace smx::multiview

SMX_REGISTER_COMPONENT(smx::multiview::ObjectRecognizerComponent, "ObjectRecognizer")
