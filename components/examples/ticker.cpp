// Ticker: publishes Payload messages at a set rate. The smallest example of a component.
#include <smx/component.h>

#include <smx/msg/types.h>

namespace smx::examples {

class Ticker : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Publishes Payload messages at a set rate, with a payload of a set size");
        m.output<msg::Payload>("out").qos("smx_writer_deep").description("the ticks");
        m.property("rate_hz", 10.0).unit("Hz").range(0.001, 100000).description("publishing rate");
        m.property("payload_bytes", 0)
            .unit("bytes")
            .range(0, 100000000)
            .dynamic()
            .description("size of the payload (dynamic: smx component set)");
        m.property("count", 0).range(0, 1e12).description("messages to publish, then stop (0: unlimited)");
        m.property("wait_for_subscribers", 0).range(0, 1000).description("publish only once `out` has this many readers");
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        count_ = property<int64_t>("count");
        waitFor_ = property<int64_t>("wait_for_subscribers");
        tick_.data().resize(static_cast<size_t>(property<int64_t>("payload_bytes")));
        every(1.0 / property<double>("rate_hz"), [this] { tick(); });
    }

    // Hot swap: the replacement goes on counting toward `count`.
    std::string saveState() override { return std::to_string(sent_); }
    void restoreState(const std::string& state) override { sent_ = std::stoll(state); }

  private:
    void tick()
    {
        if (count_ > 0 && sent_ >= count_) return;
        if (out_->subscribers() < waitFor_) return;
        tick_.data().resize(static_cast<size_t>(property<int64_t>("payload_bytes"))); // dynamic
        tick_.header().stamp_ns(0);  // stamped at publish
        if (out_->publish(tick_)) ++sent_;
        setMetric("sent", std::to_string(sent_));
        if (count_ > 0 && sent_ >= count_) setDone();  // end_when_done: ticker ends the run here
    }

    std::optional<Output<msg::Payload>> out_;
    msg::Payload tick_;
    int64_t count_ = 0;
    int64_t waitFor_ = 0;
    int64_t sent_ = 0;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Ticker, "Ticker")
