// BenchEcho: republishes every LabeledPointCloud it receives (the far end of the round trip).
#include <smx/component.h>

#include <smx/msg/types.h>

#include <fmt/format.h>

#include <chrono>
#include <optional>

namespace smx::bench {

class BenchEcho : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Benchmark: republishes every LabeledPointCloud it receives (header stamp kept); metric delivery_ms: one-way times");
        m.input<msg::LabeledPointCloud>("in").description("clouds to echo");
        m.output<msg::LabeledPointCloud>("out").description("the same clouds");
    }

    void onInit() override
    {
        out_.emplace(output<msg::LabeledPointCloud>("out"));
        input<msg::LabeledPointCloud>("in").onMessage([this](const msg::LabeledPointCloud& m) { echo(m); });
    }

  private:
    void echo(const msg::LabeledPointCloud& m)
    {
        // The input is const and publish() sets the header, so one copy is needed; into a member,
        // so that after the first cloud it reuses the vectors' storage (a memcpy, no allocation).
        // One-way delivery: the ping's publish() stamped the header (wall clock, the same machine).
        delivery_ += fmt::format("{}{:.3f}", delivery_.empty() ? "" : " ", (msg::nowNs() - m.header().stamp_ns()) * 1e-6);
        auto t0 = std::chrono::steady_clock::now();
        copy_ = m;
        auto t1 = std::chrono::steady_clock::now();
        out_->publish(copy_);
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
    std::string delivery_;  // ms from the ping's publish() to this callback, per cloud, space separated
    uint64_t echoed_ = 0;
    double copyMs_ = 0;
    double publishMs_ = 0;
};

}  // namespace smx::bench

SMX_REGISTER_COMPONENT(smx::bench::BenchEcho, "BenchEcho")
