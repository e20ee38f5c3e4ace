// GraspExecutor: the Executor (executor.h) behind ports: approaches by GraspCommands to the
// simulator (or robot), reacts to CollisionEvents with the strategy's correction (section IV-B).
#include <smx/component.h>
#include <smx/hand_pairing.h>

#include <smx/perception/eigen.h>
#include <smx/grasp/executor.h>
#include <smx/msg/types.h>
#include <smx/pairing.h>

#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace smx::grasp {

namespace {

// The executor's parameters (their defaults, with the paper's section, in executor.h).
const ParamBindings<ExecutorParams>& executorBindings()
{
    return bindOnce<ExecutorParams>([](ParamBindings<ExecutorParams>& b) {
        std::vector<std::pair<std::string, Strategy>> strategies;
        for (Strategy s : {Strategy::RandomRotation, Strategy::Translation, Strategy::Rotation, Strategy::Combined})
            strategies.emplace_back(toString(s), s);
        b.bindEnum("strategy", &ExecutorParams::strategy, strategies)
            .description("corrective offset (section IV-B; the paper's best: rotation or combined)")
            .dynamic();
        b.bind("max_corrections", &ExecutorParams::max_corrections)
            .range(0, 100)
            .description("corrections before giving up (Fig. 5: 4)");
        b.bind("seed", &ExecutorParams::seed).range(0, 1e9).description("seed of the random_rotation strategy");
        b.bind<double>("rotation_pivot_x", [](ExecutorParams& p) -> double& { return p.correction.pivot.x(); })
            .unit("m")
            .range(-0.5, 0.5)
            .description("the rotations turn the hand about the point this far ahead of the palm along its "
                         "approach (0: the palm; IV-B is silent)");
    });
}

// The plugin's own: the pairing of collisions and motion ends with the hand poses of their stamps.
const ParamBindings<HandPairingSettings>& pairingBindings()
{
    static const ParamBindings<HandPairingSettings> b = handPairingBindings(
        "a collision", "a collision or motion end waits this long for the hand pose of its stamp, logged");
    return b;
}

} // namespace

class GraspExecutorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Executes grasps with visual collision checking and corrective reactions (Schiebener, "
                      "Vahrenkamp, Asfour, section IV): retreat 2 cm, 2 cm more with half of the offset, correct the "
                      "grasp pose by the strategy, approach again");
        m.input<msg::GraspCommand>("request").optional().description(
            "grasps to execute (pre-grasp and grasp palm poses, world)");
        m.input<msg::CollisionEvent>("collision")
            .description(
                "the collision detector's verdict per image pair; a collision takes the hand pose of its stamp");
        m.input<msg::HandPose>("hand").description(
            "the hand's palm pose and fingertips, world frame, stamped as the images (the simulator's frames)");
        m.input<msg::ObjectPose>("object").optional().description(
            "the localized object (world): grasps are kept relative to it, each new approach goes to the "
            "corrected grasp on the object where it is seen at the end of the retreat (Fig. 3's visual servoing)");
        m.input<msg::GraspOutcome>("motion_result")
            .description("the end of each commanded motion (by command_seq); takes the hand pose of its stamp as where "
                         "it ended");
        m.output<msg::GraspCommand>("motion").description("straight-line hand motions: to pre-grasp, then to grasp");
        m.output<msg::GraspCorrection>("correction").description("each corrective reaction");
        m.output<msg::GraspOutcome>("outcome").description("each requested grasp's result (by its command_seq)");
        executorBindings().declare(m);
        pairingBindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(executorBindings(), executorParams_);
        HandPairingSettings pairing;
        applyProperties(pairingBindings(), pairing);
        motionOut_.emplace(output<msg::GraspCommand>("motion"));
        correctionOut_.emplace(output<msg::GraspCorrection>("correction"));
        outcomeOut_.emplace(output<msg::GraspOutcome>("outcome"));
        input<msg::GraspCommand>("request").onMessage([this](const msg::GraspCommand& c) { onRequest(c); });
        collisions_ = Collisions(pairing.nearest<Collisions::Options>());
        motionEnds_ = MotionEnds(pairing.atOrBefore<MotionEnds::Options>());
        input<msg::HandPose>("hand").onMessage([this](const msg::HandPose& h) {
            collisions_.addB(h.header().stamp_ns(), h);
            motionEnds_.addB(h.header().stamp_ns(), h);
            drain();
        });
        input<msg::ObjectPose>("object").onMessage([this](const msg::ObjectPose& o) {
            if (o.header().frame_id() != "world" && !o.header().frame_id().empty()) {
                if (!warnedObjectFrame_)
                    log().warn("object poses in frame '{}', expected 'world': ignored", o.header().frame_id());
                warnedObjectFrame_ = true;
                return;
            }
            objects_[o.header().stamp_ns()] = perception::toEigen(o.placement());
            while (objects_.size() > 64)
                objects_.erase(objects_.begin());
        });
        input<msg::CollisionEvent>("collision").onMessage([this](const msg::CollisionEvent& e) {
            // Only a collision seen in images taken after the current approach began counts.
            if (!executor_ || !e.collision() || e.header().stamp_ns() < motionStamp_) return;
            collisions_.addA(e.header().stamp_ns(), e, steadySeconds());
            drain();
        });
        input<msg::GraspOutcome>("motion_result").onMessage([this](const msg::GraspOutcome& o) {
            if (!executor_ || o.command_seq() != motionSeq_) return; // a motion replaced by a newer one
            motionEnds_.addA(o.header().stamp_ns(), o, steadySeconds());
            drain();
        });
        every(0.1, [this] { drain(); });
    }

  private:
    // The object pose (world) stamped at or before `stamp` among those that have come (not waited for: the
    // simulator localizes only while something moves); nullopt when none.
    std::optional<Eigen::Isometry3d> objectAt(int64_t stamp) const
    {
        auto it = objects_.upper_bound(stamp);
        if (it == objects_.begin()) return std::nullopt;
        return std::prev(it)->second;
    }

    // Collisions and motion ends with the hand pose of their stamp, in stamp order (never the latest hand).
    void drain()
    {
        const double t = steadySeconds();
        auto cs = collisions_.poll(t);
        auto es = motionEnds_.poll(t);
        size_t i = 0, j = 0;
        while (i < cs.size() || j < es.size()) {
            if (j == es.size() || (i < cs.size() && cs[i].key <= es[j].key)) {
                Collisions::Result& r = cs[i++];
                if (r.b)
                    onCollision(r.a, *r.b);
                else
                    log().warn("collision at stamp {} ignored: no hand pose of its stamp on {} ({})", r.key,
                               input<msg::HandPose>("hand").topic(), Collisions::explain(r));
            } else {
                MotionEnds::Result& r = es[j++];
                if (r.why != MotionEnds::Why::Paired)
                    log().warn("motion #{} ended (stamp {}): no hand pose of its time on {} ({}); {}",
                               r.a.command_seq(), r.key, input<msg::HandPose>("hand").topic(), MotionEnds::explain(r),
                               r.b ? "the newest before it is taken as where it ended" : "no hand pose at all");
                onMotionEnded(r.a, r.b);
            }
        }
    }

    void onRequest(const msg::GraspCommand& c)
    {
        applyDynamicProperties(executorBindings(), executorParams_); // strategy (smx component set)
        executor_.emplace(executorParams_);
        lastMotionMessage_.clear();
        requestSeq_ = c.header().seq();
        speed_ = c.speed();
        const std::optional<Eigen::Isometry3d> object = objectAt(c.header().stamp_ns());
        send(executor_->start(perception::toEigen(c.pregrasp()), perception::toEigen(c.grasp()), object));
        log().info("grasp #{} ({}): approaching{}", requestSeq_, toString(executorParams_.strategy),
                   object ? ", relative to the localized object" : "");
    }

    void onCollision(const msg::CollisionEvent& e, const msg::HandPose& hand)
    {
        if (!executor_ || e.header().stamp_ns() < motionStamp_) return; // a newer approach began meanwhile
        std::vector<Eigen::Vector3d> tips;
        for (const msg::Vector3& t : hand.fingertips())
            tips.push_back(perception::toEigen(t));
        const auto reaction = executor_->onCollision(perception::toEigen(hand.palm()), tips, e.fingertip());
        if (!reaction) {
            if (executor_->phase() == Executor::Phase::Done) finish();
            return;
        }
        const Correction& c = reaction->correction;
        msg::GraspCorrection m;
        m.command_seq(requestSeq_);
        m.attempt(uint32_t(c.attempt));
        m.strategy(toString(c.strategy));
        m.fingertip(c.fingertip);
        m.translation(perception::toMsg(c.offset.translation));
        m.rotation(perception::toMsg(c.offset.rotation));
        m.grasp(perception::toMsg(c.grasp));
        correctionOut_->publish(m);
        log().info("grasp #{}: collision (fingertip {}), correction {} by {}", requestSeq_, c.fingertip, c.attempt,
                   toString(c.strategy));
        send(reaction->retreat);
    }

    // `hand`: where the hand was when the motion ended (its pose at the outcome's stamp).
    void onMotionEnded(const msg::GraspOutcome& o, const std::optional<msg::HandPose>& hand)
    {
        if (!executor_ || o.command_seq() != motionSeq_) return; // a motion replaced by a newer one
        const Eigen::Isometry3d here = hand ? perception::toEigen(hand->palm()) : Eigen::Isometry3d::Identity();
        if (const auto object = objectAt(o.header().stamp_ns())) executor_->onObject(*object); // seen then
        if (!o.success()) lastMotionMessage_ = o.message();
        if (auto next = executor_->onMotionEnded(o.reached(), o.success(), here)) {
            send(*next);
        } else if (executor_->phase() == Executor::Phase::Done) {
            finish();
        }
    }

    void send(const Motion& m)
    {
        msg::GraspCommand c;
        c.pregrasp(perception::toMsg(m.via));
        c.grasp(perception::toMsg(m.to));
        c.speed(speed_);
        c.header().stamp_ns(0); // stamped at publish
        motionOut_->publish(c);
        motionSeq_ = c.header().seq();
        motionStamp_ = c.header().stamp_ns();
    }

    void finish()
    {
        msg::GraspOutcome out;
        out.command_seq(requestSeq_);
        out.success(executor_->succeeded());
        out.reached(executor_->reached());
        out.collisions(uint32_t(executor_->collisions()));
        out.corrections(uint32_t(executor_->corrections()));
        out.message(executor_->succeeded() || lastMotionMessage_.empty()
                        ? executor_->message()
                        : executor_->message() + " (" + lastMotionMessage_ + ")");
        outcomeOut_->publish(out);
        log().info("grasp #{}: {}", requestSeq_, executor_->message());
        executor_.reset();
    }

    ExecutorParams executorParams_; // as the properties set it; strategy re-read at each request
    std::optional<Output<msg::GraspCommand>> motionOut_;
    std::optional<Output<msg::GraspCorrection>> correctionOut_;
    std::optional<Output<msg::GraspOutcome>> outcomeOut_;
    std::optional<Executor> executor_;
    using Collisions = Pairing<msg::CollisionEvent, msg::HandPose>;
    using MotionEnds = Pairing<msg::GraspOutcome, msg::HandPose>;
    Collisions collisions_;                        // collisions waiting for the hand pose of their stamp
    MotionEnds motionEnds_;                        // motion ends waiting for the hand pose of their time
    std::map<int64_t, Eigen::Isometry3d> objects_; // object poses (world) by stamp
    bool warnedObjectFrame_ = false;
    uint64_t requestSeq_ = 0, motionSeq_ = 0;
    int64_t motionStamp_ = 0;
    double speed_ = 0.05;
    std::string lastMotionMessage_;
};

} // namespace smx::grasp

SMX_REGISTER_COMPONENT(smx::grasp::GraspExecutorComponent, "GraspExecutor")
