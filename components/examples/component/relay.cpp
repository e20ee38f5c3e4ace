// Relay: republishes every Payload it receives, keeping the original stamp.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <chrono>
#include <deque>
#include <thread>

namespace smx::examples {

struct RelayParams
{
    int64_t wait_for_subscribers = 0;
    int64_t buffer = 1000;
    double work_ms = 0;
};

class Relay : public Component
{
  public:
    static const ParamBindings<RelayParams>& bindings()
    {
        return bindOnce<RelayParams>([](ParamBindings<RelayParams>& b) {
            b.bind("wait_for_subscribers", &RelayParams::wait_for_subscribers)
                .range(0, 1000)
                .description("hold messages until `out` has this many readers");
            b.bind("buffer", &RelayParams::buffer).range(1, 1000000).description("messages held at most while waiting (oldest dropped)");
            b.bind("work_ms", &RelayParams::work_ms).unit("ms").range(0, 10000).description("time each message takes (a slow stage)");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Republishes every Payload it receives (stamp kept, so latency is end to end)");
        m.input<msg::Payload>("in").qos("smx_reader_deep").description("messages to relay");
        m.output<msg::Payload>("out").qos("smx_writer_deep").description("the same messages, with the relay's sequence numbers");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        applyProperties(bindings(), p_);
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) { relay(m); });
    }

  private:
    void relay(const msg::Payload& m)
    {
        if (p_.work_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(p_.work_ms));
        if (out_->subscribers() < p_.wait_for_subscribers) {
            held_.push_back(m);
            if (held_.size() > static_cast<size_t>(p_.buffer)) held_.pop_front();
            return;
        }
        for (msg::Payload& h : held_) out_->publish(h);
        held_.clear();
        copy_ = m;
        out_->publish(copy_);
    }

    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
    std::deque<msg::Payload> held_;
    RelayParams p_;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Relay, "Relay")
