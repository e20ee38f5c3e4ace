// Sink: counts Payload messages, checks their order and measures latency from header stamps.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

namespace smx::examples {

struct SinkParams
{
    int64_t expect_count = 0;  // 0: never
};

class Sink : public Component
{
  public:
    static const ParamBindings<SinkParams>& bindings()
    {
        return bindOnce<SinkParams>([](ParamBindings<SinkParams>& b) {
            b.bind("expect_count", &SinkParams::expect_count)
                .range(0, 1e12)
                .description("log a summary once this many arrived (0: never)");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Counts Payload messages, checks their order, reports latency (metrics in its status)");
        m.input<msg::Payload>("in").qos("smx_reader_deep").description("messages to count");
        bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(bindings(), p_);
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) { receive(m); });
        publishMetrics();
    }

  private:
    void receive(const msg::Payload& m)
    {
        ++received_;
        const uint64_t seq = m.header().seq();
        if (lastSeq_ != 0 && seq <= lastSeq_) ++outOfOrder_;
        if (lastSeq_ != 0 && seq > lastSeq_ + 1) lost_ += seq - lastSeq_ - 1;
        if (seq > lastSeq_) lastSeq_ = seq;
        const double latencyMs = (msg::nowNs() - m.header().stamp_ns()) * 1e-6;
        latencySumMs_ += latencyMs;
        maxLatencyMs_ = std::max(maxLatencyMs_, latencyMs);
        publishMetrics();
        if (p_.expect_count > 0 && received_ == p_.expect_count) {
            log().info("received {} messages: {} lost, {} out of order, mean latency {:.3f} ms, max {:.3f} ms",
                       received_, lost_, outOfOrder_, latencySumMs_ / received_, maxLatencyMs_);
        }
    }

    void publishMetrics()
    {
        setMetric("received", std::to_string(received_));
        setMetric("lost", std::to_string(lost_));
        setMetric("out_of_order", std::to_string(outOfOrder_));
        setMetric("last_seq", std::to_string(lastSeq_));
        setMetric("mean_latency_ms", fmt::format("{:.3f}", received_ ? latencySumMs_ / received_ : 0.0));
    }

    SinkParams p_;
    int64_t received_ = 0;
    uint64_t lost_ = 0;
    uint64_t outOfOrder_ = 0;
    uint64_t lastSeq_ = 0;
    double latencySumMs_ = 0;
    double maxLatencyMs_ = 0;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Sink, "Sink")
