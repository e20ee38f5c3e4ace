// Ticker: publishes Payload messages at a set rate. The smallest example of a component.
#include <smx/component.h>

#include <smx/msg/types.h>

namespace smx::examples {

// The properties, with their defaults: bound to the component's properties below (smx/params.h).
struct TickerParams
{
    double rate_hz = 10.0;
    int64_t payload_bytes = 0;
    int64_t count = 0;  // 0: unlimited
    int64_t wait_for_subscribers = 0;
};

class Ticker : public Component
{
  public:
    static const ParamBindings<TickerParams>& bindings()
    {
        return bindOnce<TickerParams>([](ParamBindings<TickerParams>& b) {
            b.bind("rate_hz", &TickerParams::rate_hz).unit("Hz").range(0.001, 100000).description("publishing rate");
            b.bind("payload_bytes", &TickerParams::payload_bytes)
                .unit("bytes")
                .range(0, 100000000)
                .dynamic()
                .description("size of the payload (dynamic: smx component set)");
            b.bind("count", &TickerParams::count).range(0, 1e12).description("messages to publish, then stop (0: unlimited)");
            b.bind("wait_for_subscribers", &TickerParams::wait_for_subscribers)
                .range(0, 1000)
                .description("publish only once `out` has this many readers");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Publishes Payload messages at a set rate, with a payload of a set size");
        m.output<msg::Payload>("out").qos("smx_writer_deep").description("the ticks");
        bindings().declare(m);
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        applyProperties(bindings(), p_);
        tick_.data().resize(static_cast<size_t>(p_.payload_bytes));
        every(1.0 / p_.rate_hz, [this] { tick(); });
    }

    // Hot swap: the replacement goes on counting toward `count`.
    std::string saveState() override { return std::to_string(sent_); }
    void restoreState(const std::string& state) override { sent_ = std::stoll(state); }

  private:
    void tick()
    {
        if (p_.count > 0 && sent_ >= p_.count) return;
        if (out_->subscribers() < p_.wait_for_subscribers) return;
        applyDynamicProperties(bindings(), p_);  // payload_bytes
        tick_.data().resize(static_cast<size_t>(p_.payload_bytes));
        tick_.header().stamp_ns(0);  // stamped at publish
        if (out_->publish(tick_)) ++sent_;
        setMetric("sent", std::to_string(sent_));
        if (p_.count > 0 && sent_ >= p_.count) setDone();  // end_when_done: ticker ends the run here
    }

    std::optional<Output<msg::Payload>> out_;
    msg::Payload tick_;
    TickerParams p_;
    int64_t sent_ = 0;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Ticker, "Ticker")
