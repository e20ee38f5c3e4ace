// GraspExecutor: the Executor (executor.h) behind ports: approaches by GraspCommands to the
// simulator (or robot), reacts to CollisionEvents with the strategy's correction (section IV-B).
#include <smx/component.h>

#include <smx/convert/eigen.h>
#include <smx/grasp/executor.h>
#include <smx/msg/types.h>

#include <optional>

namespace smx::grasp {

class GraspExecutorComponent : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Executes grasps with visual collision checking and corrective reactions (Schiebener, "
                      "Vahrenkamp, Asfour, section IV): retreat 2 cm, 2 cm more with half of the offset, correct the "
                      "grasp pose by the strategy, approach again");
        m.input<msg::GraspCommand>("request").optional().description("grasps to execute (pre-grasp and grasp palm poses, world)");
        m.input<msg::CollisionEvent>("collision").description("the collision detector's verdict per image pair");
        m.input<msg::HandPose>("hand").description("the hand's palm pose and fingertips, world frame");
        m.input<msg::ObjectPose>("object").optional().description(
            "the localized object (world): grasps are kept relative to it, each new approach goes to the "
            "corrected grasp on the object where it is seen now (Fig. 3's visual servoing)");
        m.input<msg::GraspOutcome>("motion_result").description("the end of each commanded motion (by command_seq)");
        m.output<msg::GraspCommand>("motion").description("straight-line hand motions: to pre-grasp, then to grasp");
        m.output<msg::GraspCorrection>("correction").description("each corrective reaction");
        m.output<msg::GraspOutcome>("outcome").description("each requested grasp's result (by its command_seq)");
        m.enumeration("strategy", "rotation", {"random_rotation", "translation", "rotation", "combined"})
            .description("corrective offset (section IV-B; the paper's best: rotation or combined)")
            .dynamic();
        m.property("max_corrections", 4).range(0, 100).description("corrections before giving up (Fig. 5: 4)");
        m.property("seed", 1).range(0, 1e9).description("seed of the random_rotation strategy");
    }

    void onInit() override
    {
        motionOut_.emplace(output<msg::GraspCommand>("motion"));
        correctionOut_.emplace(output<msg::GraspCorrection>("correction"));
        outcomeOut_.emplace(output<msg::GraspOutcome>("outcome"));
        input<msg::GraspCommand>("request").onMessage([this](const msg::GraspCommand& c) { onRequest(c); });
        input<msg::HandPose>("hand").onMessage([this](const msg::HandPose& h) { hand_ = h; });
        input<msg::ObjectPose>("object").onMessage([this](const msg::ObjectPose& o) {
            if (o.header().frame_id() != "world" && !o.header().frame_id().empty()) {
                if (!warnedObjectFrame_)
                    log().warn("object poses in frame '{}', expected 'world': ignored", o.header().frame_id());
                warnedObjectFrame_ = true;
                return;
            }
            object_ = convert::toEigen(o.placement());
            if (executor_) executor_->onObject(*object_);
        });
        input<msg::CollisionEvent>("collision").onMessage([this](const msg::CollisionEvent& e) { onCollision(e); });
        input<msg::GraspOutcome>("motion_result").onMessage([this](const msg::GraspOutcome& o) { onMotionEnded(o); });
    }

  private:
    void onRequest(const msg::GraspCommand& c)
    {
        ExecutorParams p;
        p.strategy = strategyFromString(property<std::string>("strategy"));
        p.max_corrections = static_cast<int>(property<int64_t>("max_corrections"));
        p.seed = static_cast<uint32_t>(property<int64_t>("seed"));
        executor_.emplace(p);
        lastMotionMessage_.clear();
        requestSeq_ = c.header().seq();
        speed_ = c.speed();
        send(executor_->start(convert::toEigen(c.pregrasp()), convert::toEigen(c.grasp()), object_));
        log().info("grasp #{} ({}): approaching{}", requestSeq_, property<std::string>("strategy"),
                   object_ ? ", relative to the localized object" : "");
    }

    void onCollision(const msg::CollisionEvent& e)
    {
        // Only a collision seen in images taken after the current approach began counts.
        if (!executor_ || !e.collision() || !hand_ || e.header().stamp_ns() < motionStamp_) return;
        std::vector<Eigen::Vector3d> tips;
        for (const msg::Vector3& t : hand_->fingertips()) tips.push_back(convert::toEigen(t));
        const auto reaction = executor_->onCollision(convert::toEigen(hand_->palm()), tips, e.fingertip());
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
        m.translation(convert::toMsg(c.offset.translation));
        m.rotation(convert::toMsg(c.offset.rotation));
        m.grasp(convert::toMsg(c.grasp));
        correctionOut_->publish(m);
        log().info("grasp #{}: collision (fingertip {}), correction {} by {}", requestSeq_, c.fingertip, c.attempt,
                   toString(c.strategy));
        send(reaction->retreat);
    }

    void onMotionEnded(const msg::GraspOutcome& o)
    {
        if (!executor_ || o.command_seq() != motionSeq_) return; // a motion replaced by a newer one
        const Eigen::Isometry3d here = hand_ ? convert::toEigen(hand_->palm()) : Eigen::Isometry3d::Identity();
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
        c.pregrasp(convert::toMsg(m.via));
        c.grasp(convert::toMsg(m.to));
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

    std::optional<Output<msg::GraspCommand>> motionOut_;
    std::optional<Output<msg::GraspCorrection>> correctionOut_;
    std::optional<Output<msg::GraspOutcome>> outcomeOut_;
    std::optional<Executor> executor_;
    std::optional<msg::HandPose> hand_;
    std::optional<Eigen::Isometry3d> object_;
    bool warnedObjectFrame_ = false;
    uint64_t requestSeq_ = 0, motionSeq_ = 0;
    int64_t motionStamp_ = 0;
    double speed_ = 0.05;
    std::string lastMotionMessage_;
};

}  // namespace smx::grasp

SMX_REGISTER_COMPONENT(smx::grasp::GraspExecutorComponent, "GraspExecutor")
