// Test-only components: one that fails where it is told to.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <chrono>
#include <stdexcept>
#include <thread>

namespace smx::testing {

class Thrower : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Throws in the lifecycle hook or callback named by fail_in (for tests)");
        m.input<msg::Payload>("in").optional().description("messages; fail_in: callback throws on the first");
        m.output<msg::Payload>("out").description("publishes each message it got, unless it failed");
        m.enumeration("fail_in", "connect", {"none", "init", "connect", "callback", "exit"})
            .description("where to throw");
    }

    void onInit() override
    {
        failIn_ = property<std::string>("fail_in");
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            if (failIn_ == "callback") throw std::runtime_error("thrown in the input callback");
            copy_ = m;
            out_->publish(copy_);
        });
        if (failIn_ == "init") throw std::runtime_error("thrown in onInit");
    }
    void onConnect() override
    {
        if (failIn_ == "connect") throw std::runtime_error("thrown in onConnect");
    }
    void onExit() override
    {
        if (failIn_ == "exit") throw std::runtime_error("thrown in onExit");
    }

  private:
    std::string failIn_;
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
};

// Blocks in its input callback, as a component stuck in a driver call or a deadlock would.
class Blocker : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Relays Payloads; its callback blocks for block_s on message block_on (for watchdog tests)");
        m.input<msg::Payload>("in").description("messages");
        m.output<msg::Payload>("out").description("each message, once the callback returns");
        m.property("block_on", 10).range(1, 1e9).description("the message (counted from 1) whose callback blocks");
        m.property("block_s", 3600.0).unit("s").range(0, 86400).description("how long it blocks");
    }

    void onInit() override
    {
        blockOn_ = property<int64_t>("block_on");
        blockS_ = property<double>("block_s");
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            if (++received_ == blockOn_) {
                log().info("blocking for {} s in the callback of message {}", blockS_, received_);
                std::this_thread::sleep_for(std::chrono::duration<double>(blockS_));
            }
            setMetric("received", std::to_string(received_));
            copy_ = m;
            out_->publish(copy_);
        });
    }

  private:
    int64_t blockOn_ = 10, received_ = 0;
    double blockS_ = 0;
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
};

// Takes work_s over each cloud, as a consumer slower than its camera (for the bounded input queue).
class SlowCloudSink : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Spends work_s on each PointCloud it receives (for tests of bounded input queues)");
        m.input<msg::PointCloud>("in").description("clouds");
        m.property("work_s", 1.0).unit("s").range(0, 3600).description("time spent on each cloud");
    }

    void onInit() override
    {
        workS_ = property<double>("work_s");
        input<msg::PointCloud>("in").onMessage([this](const msg::PointCloud&) {
            std::this_thread::sleep_for(std::chrono::duration<double>(workS_));
            setMetric("received", std::to_string(++received_));
        });
    }

  private:
    double workS_ = 1;
    int64_t received_ = 0;
};

}  // namespace smx::testing

SMX_REGISTER_COMPONENT(smx::testing::SlowCloudSink, "SlowCloudSink")
SMX_REGISTER_COMPONENT(smx::testing::Thrower, "Thrower")
SMX_REGISTER_COMPONENT(smx::testing::Blocker, "Blocker")
