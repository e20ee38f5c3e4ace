// PushVerifier: LCCP segments become object hypotheses; the robot pushes one, and what moved
// verifies, corrects and extends it (Schiebener, Ude, Asfour; the deliverable's section 2.2).
#include <smx/component.h>
#include <smx/push_verifier/session.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace smx::push_verifier {
namespace {

RgbdCloud toRgbd(const msg::PointCloud& m)
{
    RgbdCloud c;
    c.width = m.width();
    c.height = m.height();
    c.xyz = m.xyz();
    c.rgb = m.rgb();
    return c;
}

// The points of a view, copied: the one copy a cloud takes here on the view path.
RgbdCloud toRgbd(const CloudView& v)
{
    RgbdCloud c;
    c.width = v.width;
    c.height = v.height;
    const size_t n = v.points();
    c.xyz.assign(v.xyz, v.xyz + 3 * n);
    c.rgb.assign(v.rgb, v.rgb + 3 * n);
    return c;
}

// A cloud as the verifier keeps it: its header and its points in the form the analysis takes.
struct KeptCloud
{
    msg::Header header;
    std::optional<RgbdCloud> cloud;          // empty once handed to the session (it moves it)
    std::optional<msg::PointCloud> message;  // the copying path only: the message as received, kept as before
};

// A segmentation as the verifier keeps it: the labels alone.
struct KeptLabels
{
    msg::Header header;
    std::vector<uint32_t> labels;
};

msg::Vector3 vec(const Eigen::Vector3f& v)
{
    msg::Vector3 o;
    o.x(v.x());
    o.y(v.y());
    o.z(v.z());
    return o;
}

// What the component's properties set: the session's parameters (their defaults are the paper's, in
// session.h and the structs it holds) and the plugin's own waits.
struct Settings
{
    SessionParams session;
    double afterCloudWaitS = 5.0;    // a push result whose cloud has not come is logged after this long
    double pushResultWaitS = 10.0;   // a push whose result has not come is logged after this long
};

const ParamBindings<Settings>& bindings()
{
    return bindOnce<Settings>([](ParamBindings<Settings>& b) {
        b.bind<int>("max_pushes", [](Settings& s) -> int& { return s.session.maxPushes; })
            .range(1, 20)
            .description("pushes of a verified object (section IV-B)");
        b.bind<int>("max_attempts", [](Settings& s) -> int& { return s.session.maxAttempts; })
            .range(1, 50)
            .description("pushes that moved nothing before giving up");
        b.bind<float>("push_distance", [](Settings& s) -> float& { return s.session.push.distance; })
            .unit("m")
            .range(0.1, 0.2)
            .description("section III-B: 10-20 cm");
        b.bind<float>("push_speed", [](Settings& s) -> float& { return s.session.push.speed; })
            .unit("m/s")
            .range(0.001, 1)
            .description("pusher speed");
        b.bind<size_t>("min_hypothesis_points", [](Settings& s) -> size_t& { return s.session.minSegmentPoints; })
            .range(10, 1000000)
            .description("smaller segments are not pushed");
        b.bind<float>("max_color_distance_m", [](Settings& s) -> float& { return s.session.motion.maxColorDistanceM; })
            .unit("m")
            .range(0.0, 1.0)
            .description("section IV-A: the maximal colour distance is worth this cartesian distance");
        b.bind("after_cloud_wait_s", &Settings::afterCloudWaitS)
            .unit("s")
            .range(0.1, 600)
            .description("a push result whose cloud has not come after this long is logged (and still waited for)");
        b.bind("push_result_wait_s", &Settings::pushResultWaitS)
            .unit("s")
            .range(0.1, 600)
            .description("a push whose result has not come after this long is logged (and still waited for)");
        b.bind<float>("min_motion", [](Settings& s) -> float& { return s.session.motion.minMotion; })
            .unit("m")
            .range(0.0, 1.0)
            .description("footnote 3: accepted motions");
    });
}

}  // namespace

class PushVerifier : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Verifies LCCP segments by pushing them: change detection, ICP, verification, extension");
        m.input<msg::PointCloud>("cloud").description("the scene before and after each push");
        m.input<msg::LabeledPointCloud>("labels").description("segments of the first cloud (LccpSegmenter)");
        m.input<msg::PushResult>("push_result").optional().description("the end of a push");
        m.output<msg::PushCommand>("push").description("the push to execute");
        m.output<msg::ObjectHypotheses>("hypotheses").description("the hypotheses after every step");
        m.output<msg::VerifiedObject>("verified").description("the followed object after every push");
        bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(bindings(), settings_);
        push_.emplace(output<msg::PushCommand>("push"));
        hypotheses_.emplace(output<msg::ObjectHypotheses>("hypotheses"));
        verified_.emplace(output<msg::VerifiedObject>("verified"));
        cloudTopic_ = input<msg::PointCloud>("cloud").topic();
        if (cloudViewsOn()) {
            // Views: of a cloud only its points are copied, once, into what the analysis takes; of a
            // segmentation only its labels.
            input<msg::PointCloud>("cloud").onView([this](const CloudView& v) {
                KeptCloud k;
                k.header = *v.header;
                k.cloud = toRgbd(v);
                countCloudCopy(cloudTopic_, "verifier: view -> RgbdCloud", v.points(), k.header.stamp_ns());
                if (!v.intact()) return;  // overwritten while copied (the port counts it and logs the first)
                onCloud(std::move(k));
            });
            input<msg::LabeledPointCloud>("labels").onView([this](const CloudView& v) {
                KeptLabels l{*v.header, std::vector<uint32_t>(v.labels, v.labels + v.points())};
                if (v.intact()) onLabels(std::move(l));
            });
        } else {
            // The copying path, as it was ($SMX_CLOUD_VIEWS=off): the port's message, a copy of it kept,
            // and that converted (which was done at the analysis; here on receipt, the same copies).
            input<msg::PointCloud>("cloud").onMessage([this](const msg::PointCloud& m) {
                KeptCloud k;
                k.header = m.header();
                k.message = m;
                countCloudCopy(cloudTopic_, "verifier: message -> queue", m.width() * size_t{m.height()}, k.header.stamp_ns());
                k.cloud = toRgbd(*k.message);
                countCloudCopy(cloudTopic_, "verifier: message -> RgbdCloud", m.width() * size_t{m.height()}, k.header.stamp_ns());
                onCloud(std::move(k));
            });
            input<msg::LabeledPointCloud>("labels").onMessage([this](const msg::LabeledPointCloud& m) {
                onLabels(KeptLabels{m.header(), m.labels()});
            });
        }
        input<msg::PushResult>("push_result").onMessage([this](const msg::PushResult& m) { onPushResult(m); });
        every(0.1, [this] {
            flushPush();
            resendToNewReaders();
            warnLateCloud();
            warnLateResult();
        });
    }

  private:
    void onCloud(KeptCloud k)
    {
        // From the simulator's render (the stamp) to the points here, ready for the analysis.
        ++cloudsReceived_;
        setMetric("clouds", std::to_string(cloudsReceived_));
        setMetric("cloud_ms", fmt::format("{:.3f}", (msg::nowNs() - k.header.stamp_ns()) * 1e-6));
        const int64_t stamp = k.header.stamp_ns();
        clouds_.push_back(std::move(k));
        if (clouds_.size() > 4) clouds_.pop_front();
        // The push result came first and names this cloud, or one before it that did not come (lost on
        // the way), as its "after" (never paired by arrival).
        if (pendingResult_ && stamp >= pendingResult_->cloud_stamp_ns()) {
            const msg::PushResult r = std::move(*pendingResult_);
            pendingResult_.reset();
            afterPush(r, clouds_.back());
        }
        // The labels of this cloud came first (two topics keep no order between them): start now.
        if (!session_ && pendingLabels_ && pendingLabels_->header.stamp_ns() == stamp) {
            KeptLabels labels = std::move(*pendingLabels_);
            pendingLabels_.reset();
            onLabels(std::move(labels));
        }
    }

    // The first segmentation starts a session, once its cloud is there too.
    void onLabels(KeptLabels m)
    {
        if (session_) return;
        KeptCloud* cloud = cloudStamped(m.header.stamp_ns());
        if (!cloud) {
            pendingLabels_ = std::move(m);
            return;
        }
        pendingLabels_.reset();
        session_.emplace(settings_.session);
        auto plan = session_->start(take(*cloud), m.labels);
        log().info("{} hypotheses from {} segments; table normal ({:.2f}, {:.2f}, {:.2f})",
                   session_->hypotheses().size(), countLabels(m.labels), session_->table().up.x(),
                   session_->table().up.y(), session_->table().up.z());
        publishHypotheses(m.header.seq());
        sendPush(plan);
    }

    // The points of a kept cloud for the session, which moves them in; a cloud taken before (only a
    // push result naming no cloud can take one twice) is given as a copy of the session's.
    RgbdCloud take(KeptCloud& k)
    {
        if (k.cloud) {
            RgbdCloud c = std::move(*k.cloud);
            k.cloud.reset();
            return c;
        }
        return session_ ? session_->cloud() : RgbdCloud{};
    }

    // The cloud after a push is the one its result names (cloud_stamp_ns): it may come before or after
    // the result, over another path; until it has come the result waits. When a cloud stamped later
    // comes instead (the named one lost on the way: a stream over a lossy hop), that one is taken: it
    // too shows the scene after the push settled. A result that names none (a robot that does not
    // say) takes the newest cloud, as before, and says so once.
    void onPushResult(const msg::PushResult& r)
    {
        if (!session_ || !waiting_) return;
        waiting_ = false;
        if (resultLateLogged_) log().info("push #{}: its result came; going on", r.command_seq());
        resultLateLogged_ = false;
        if (r.cloud_stamp_ns() == 0) {
            if (!unnamedLogged_)
                log().warn("push #{}: the push result names no cloud (cloud_stamp_ns 0): the newest cloud is taken as "
                           "the one after the push, which is right only if it came after the push settled",
                           r.command_seq());
            unnamedLogged_ = true;
            if (!clouds_.empty()) afterPush(r, clouds_.back());
            return;
        }
        if (KeptCloud* c = cloudAtOrAfter(r.cloud_stamp_ns())) {
            afterPush(r, *c);
            return;
        }
        pendingResult_ = r;
        pendingSince_ = std::chrono::steady_clock::now();
        lateLogged_ = false;
    }

    // Sent, and no result yet: said once (the robot, or the link to it, may be down).
    void warnLateResult()
    {
        if (!waiting_ || resultLateLogged_) return;
        const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - pushSentAt_).count();
        if (waited < settings_.pushResultWaitS) return;
        log().warn("push: no result on {} {:.1f} s after the push command went out on {} ({} reader(s)); still "
                   "waiting for it",
                   input<msg::PushResult>("push_result").topic(), waited, push_->topic(), push_->subscribers());
        resultLateLogged_ = true;
    }

    void warnLateCloud()
    {
        if (!pendingResult_ || lateLogged_) return;
        const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - pendingSince_).count();
        if (waited < settings_.afterCloudWaitS) return;
        log().warn("push #{}: the cloud after it (stamp {}, named by the push result) has not come on {} within {:.1f} "
                   "s; still waiting for it",
                   pendingResult_->command_seq(), pendingResult_->cloud_stamp_ns(),
                   input<msg::PointCloud>("cloud").topic(), waited);
        lateLogged_ = true;
    }

    void afterPush(const msg::PushResult& r, KeptCloud& after)
    {
        const int64_t afterStamp = after.header.stamp_ns();
        if (r.cloud_stamp_ns() != 0 && afterStamp != r.cloud_stamp_ns())
            log().info("push #{}: its cloud (stamp {}) did not come; the later cloud of stamp {} is taken as the "
                       "scene after the push",
                       r.command_seq(), r.cloud_stamp_ns(), afterStamp);
        else if (lateLogged_)
            log().info("push #{}: its cloud came; going on", r.command_seq());
        lateLogged_ = false;
        std::optional<PushPlan> next;
        const auto t0 = std::chrono::steady_clock::now();
        const StepReport s = session_->afterPush(take(after), next);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        setMetric("analysis_ms", fmt::format("{:.0f}", ms));
        if (!r.success()) log().warn("push #{} reported failure: {}", r.command_seq(), r.message());
        if (s.verified) {
            log().info("push {}: {} points changed; object {} verified: {} points confirmed, {} candidates ({:.0f} ms)",
                       s.push, s.changedPoints, s.hypothesis, s.verifiedPoints, s.candidatePoints, ms);
        } else {
            log().info("push {}: {} points changed; {} ({:.0f} ms)", s.push, s.changedPoints, s.reason, ms);
        }
        setMetric("pushes", std::to_string(s.push));
        setMetric("verified_points", std::to_string(s.verifiedPoints));
        publishVerified(s, afterStamp);
        publishHypotheses(after.header.seq());
        sendPush(next);
    }

    void sendPush(const std::optional<PushPlan>& plan)
    {
        if (!plan) {
            log().info("done after {} pushes ({} of a verified object)", session_->pushes(), session_->verifiedPushes());
            setDone();
            return;
        }
        msg::PushCommand c;
        c.header().frame_id("camera");
        c.target_id(0);
        c.contact_point(vec(plan->contact));
        c.direction(vec(plan->direction));
        c.distance(plan->distance);
        c.speed(plan->speed);
        pendingPush_ = c;
        flushPush();
    }

    // A push goes out once a reader of it is matched: published before (a verifier that has just
    // started, its inputs already there), the command would reach nobody and the session would wait
    // for a result forever (seen once in the chaos test). Retried on a 0.1 s timer.
    void flushPush()
    {
        if (!pendingPush_) return;
        if (push_->subscribers() == 0) {
            if (!waitingLogged_) log().info("the push waits for a reader of {}", push_->topic());
            waitingLogged_ = true;
            return;
        }
        waitingLogged_ = false;
        // Stamped once: sent again (below), the command keeps it, and the robot knows it for the same push.
        if (pendingPush_->header().stamp_ns() == 0) pendingPush_->header().stamp_ns(msg::nowNs());
        waiting_ = push_->publish(*pendingPush_);
        pushSentAt_ = std::chrono::steady_clock::now();
        sentPush_ = pendingPush_;
        sentToReaders_ = push_->subscribers();
        pendingPush_.reset();
        if (!waiting_) log().error("could not publish the push command");
    }

    // A reader of the push that matched after the command went out (with a reader matched already: a
    // tool watching the topic) never got it, volatile as it is: when that is the robot, no result ever
    // comes (seen under load, the simulator starting while a watcher was there). So while the result has
    // not come, the command goes again, same stamp, to each newly matched reader; a robot that executed
    // it already ignores it by that stamp (TabletopSimulator's TableTop).
    void resendToNewReaders()
    {
        const int readers = push_->subscribers();
        if (!waiting_ || !sentPush_) {
            sentToReaders_ = readers;
            return;
        }
        if (readers > sentToReaders_) {
            log().info("push: {} reader(s) of {} matched since the command went out and its result has not come: "
                       "sent again (stamp {})",
                       readers - sentToReaders_, push_->topic(), sentPush_->header().stamp_ns());
            push_->publish(*sentPush_);
        }
        sentToReaders_ = readers;
    }

    void publishHypotheses(uint64_t cloudSeq)
    {
        msg::ObjectHypotheses out;
        out.cloud_seq(cloudSeq);
        auto add = [&](const Hypothesis& h, float confidence) {
            msg::ObjectHypothesis o;
            o.id(h.id);
            o.point_indices(h.points);
            o.confidence(confidence);
            out.hypotheses().push_back(o);
        };
        if (const Hypothesis* t = session_->tracked()) {
            add(*t, 1.0f);
        } else {
            for (const Hypothesis& h : session_->hypotheses()) add(h, 0.5f);
        }
        hypotheses_->publish(out);
    }

    void publishVerified(const StepReport& s, int64_t cloudStamp)
    {
        const Hypothesis* t = session_->tracked();
        msg::VerifiedObject v;
        v.object_id(s.hypothesis);
        v.hypothesis_id(s.hypothesis);
        v.verified(s.verified);
        v.pushes(uint32_t(s.push));
        if (t) v.point_indices(t->points);
        const Eigen::Quaternionf q(s.motion.rotation());
        msg::Pose pose;
        pose.position(vec(s.motion.translation()));
        msg::Quaternion mq;
        mq.x(q.x());
        mq.y(q.y());
        mq.z(q.z());
        mq.w(q.w());
        pose.orientation(mq);
        v.motion(pose);
        v.confidence(t && !t->points.empty() ? float(s.verifiedPoints) / float(t->points.size()) : 0.0f);
        v.header().stamp_ns(cloudStamp);  // the cloud its point indices refer to
        verified_->publish(v);
    }

    // The cloud of that stamp, else the earliest stamped after it, not yet taken by the session (one
    // taken is older than any stamp a later push result names); nullptr when neither has come.
    KeptCloud* cloudAtOrAfter(int64_t stamp)
    {
        KeptCloud* best = nullptr;
        for (auto& c : clouds_) {
            if (!c.cloud) continue;
            const int64_t s = c.header.stamp_ns();
            if (s >= stamp && (!best || s < best->header.stamp_ns())) best = &c;
        }
        return best;
    }

    KeptCloud* cloudStamped(int64_t stamp)
    {
        for (auto& c : clouds_) {
            if (c.header.stamp_ns() == stamp) return &c;
        }
        return nullptr;
    }

    static size_t countLabels(const std::vector<uint32_t>& labels)
    {
        uint32_t maxLabel = 0;
        for (uint32_t l : labels) maxLabel = std::max(maxLabel, l);
        return maxLabel;
    }

    Settings settings_;
    std::optional<VerificationSession> session_;
    std::string cloudTopic_;
    std::deque<KeptCloud> clouds_;
    uint64_t cloudsReceived_ = 0;
    bool waiting_ = false;
    std::optional<msg::PushCommand> pendingPush_;       // built, not yet sent (no reader matched)
    std::optional<msg::PushCommand> sentPush_;          // the last one sent (its stamp names it)
    int sentToReaders_ = 0;                             // the push's readers when it was (last) sent
    std::optional<KeptLabels> pendingLabels_;              // the latest labels whose cloud has not come yet
    std::optional<msg::PushResult> pendingResult_;         // a push result whose "after" cloud has not come yet
    std::chrono::steady_clock::time_point pendingSince_;
    bool lateLogged_ = false, unnamedLogged_ = false, resultLateLogged_ = false;
    std::chrono::steady_clock::time_point pushSentAt_;
    bool waitingLogged_ = false;
    std::optional<Output<msg::PushCommand>> push_;
    std::optional<Output<msg::ObjectHypotheses>> hypotheses_;
    std::optional<Output<msg::VerifiedObject>> verified_;
};

}  // namespace smx::push_verifier

SMX_REGISTER_COMPONENT(smx::push_verifier::PushVerifier, "PushVerifier")
