// Relay: republishes every Payload it receives, keeping the original stamp.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <deque>

namespace smx::examples {

class Relay : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Republishes every Payload it receives (stamp kept, so latency is end to end)");
        m.input<msg::Payload>("in").qos("smx_reader_deep").description("messages to relay");
        m.output<msg::Payload>("out").qos("smx_writer_deep").description("the same messages, with the relay's sequence numbers");
        m.property("wait_for_subscribers", 0)
            .range(0, 1000)
            .description("hold messages until `out` has this many readers");
        m.property("buffer", 1000).range(1, 1000000).description("messages held at most while waiting (oldest dropped)");
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        waitFor_ = property<int64_t>("wait_for_subscribers");
        capacity_ = static_cast<size_t>(property<int64_t>("buffer"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) { relay(m); });
    }

  private:
    void relay(const msg::Payload& m)
    {
        if (out_->subscribers() < waitFor_) {
            held_.push_back(m);
            if (held_.size() > capacity_) held_.pop_front();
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
    int64_t waitFor_ = 0;
    size_t capacity_ = 1000;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Relay, "Relay")
