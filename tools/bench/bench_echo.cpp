// BenchEcho: republishes every LabeledPointCloud it receives (the far end of the round trip).
#include <smx/component.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <cstring>
#include <optional>

namespace smx::bench {

struct EchoParams
{
    bool no_copy = false;  // onView and a loan instead of onMessage and publish(msg)
};

class BenchEcho : public Component
{
  public:
    static const ParamBindings<EchoParams>& bindings()
    {
        return bindOnce<EchoParams>([](ParamBindings<EchoParams>& b) {
            b.bind("no_copy", &EchoParams::no_copy)
                .description("take the input with onView and publish into a loan (Output::loan), not onMessage and "
                             "publish(msg)");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Benchmark: republishes every LabeledPointCloud it receives (header stamp kept); metric "
                      "delivery_ms: one-way times");
        m.input<msg::LabeledPointCloud>("in").description("clouds to echo");
        m.output<msg::LabeledPointCloud>("out").description("the same clouds");
        bindings().declare(m);
    }

    void onInit() override
    {
        EchoParams p;
        applyProperties(bindings(), p);
        out_.emplace(output<msg::LabeledPointCloud>("out"));
        auto in = input<msg::LabeledPointCloud>("in");
        noCopy_ = p.no_copy;
        if (noCopy_)
            in.onView([this](const CloudView& v) { echo(v); });
        else
            in.onMessage([this](const msg::LabeledPointCloud& m) { echo(m); });
    }

  private:
    // One-way delivery: the ping's publish() stamped the header (wall clock, the same machine).
    void stampDelivery(const msg::Header& h)
    {
        delivery_ += fmt::format("{}{:.3f}", delivery_.empty() ? "" : " ", (msg::nowNs() - h.stamp_ns()) * 1e-6);
    }

    void echo(const msg::LabeledPointCloud& m)
    {
        // The input is const and publish() sets the header, so one copy is needed; into a member,
        // so that after the first cloud it reuses the vectors' storage (a memcpy, no allocation).
        stampDelivery(m.header());
        auto t0 = std::chrono::steady_clock::now();
        copy_ = m;
        republish(t0);
    }

    // The view copied into a loan: one copy, as the message's above.
    void echo(const CloudView& v)
    {
        stampDelivery(*v.header);
        auto t0 = std::chrono::steady_clock::now();
        const size_t n = v.points();
        CloudLoan loan = out_->loan(v.width, v.height);
        std::memcpy(loan.xyz(), v.xyz, 3 * n * sizeof(float));
        std::memcpy(loan.rgb(), v.rgb, 3 * n);
        std::memcpy(loan.labels(), v.labels, n * sizeof(uint32_t));
        loan.frameId = v.header->frame_id();
        loan.stampNs = v.header->stamp_ns();
        auto t1 = std::chrono::steady_clock::now();
        out_->publish(loan);
        account(t0, t1);
    }

    void republish(std::chrono::steady_clock::time_point t0)
    {
        auto t1 = std::chrono::steady_clock::now();
        out_->publish(copy_);
        account(t0, t1);
    }

    // Metrics: t0..t1 the copy, t1..now the publish.
    void account(std::chrono::steady_clock::time_point t0, std::chrono::steady_clock::time_point t1)
    {
        auto t2 = std::chrono::steady_clock::now();
        copyMs_ += std::chrono::duration<double, std::milli>(t1 - t0).count();
        publishMs_ += std::chrono::duration<double, std::milli>(t2 - t1).count();
        ++echoed_;
        {
            setMetric("echoed", std::to_string(echoed_));
            setMetric("copy_ms_mean", fmt::format("{:.3f}", copyMs_ / echoed_));
            setMetric("publish_ms_mean", fmt::format("{:.3f}", publishMs_ / echoed_));
            setMetric("delivery_ms", delivery_);
        }
    }

    std::optional<Output<msg::LabeledPointCloud>> out_;
    msg::LabeledPointCloud copy_;
    bool noCopy_ = false;
    std::string delivery_;  // ms from the ping's publish() to this callback, per cloud, space separated
    uint64_t echoed_ = 0;
    double copyMs_ = 0;
    double publishMs_ = 0;
};

}  // namespace smx::bench

SMX_REGISTER_COMPONENT(smx::bench::BenchEcho, "BenchEcho")
