// BenchStreamPing: see crosshost_ping.h.
#include "crosshost_ping.h"

#include "bench_common.h"

#include <smx/component.h>

#include <chrono>
#include <map>
#include <optional>

SMX_BENCH_EXPORT_RESULTS(smx::bench::StreamPingResults, smx_bench_stream_ping_results)

namespace smx::bench {

struct StreamPingParams
{
    double rate_hz = 5.0;   // clouds per second
    int64_t count = 100;    // clouds to send
    CloudSize size;
    double settle_s = 1.0;  // wait after both directions matched before the first cloud
    double timeout_s = 3.0; // wait for the last echoes after the last cloud
};

class BenchStreamPing : public Component
{
  public:
    static const ParamBindings<StreamPingParams>& bindings()
    {
        return bindOnce<StreamPingParams>([](ParamBindings<StreamPingParams>& b) {
            b.bind("rate_hz", &StreamPingParams::rate_hz).unit("Hz").range(0.1, 1000).description("clouds per second");
            b.bind("count", &StreamPingParams::count).range(1, 1e7).description("clouds to send");
            b.include(cloudSizeBindings(), [](StreamPingParams& p) -> CloudSize& { return p.size; });
            b.bind("settle_s", &StreamPingParams::settle_s)
                .unit("s")
                .range(0, 60)
                .description("wait after both directions matched before the first cloud");
            b.bind("timeout_s", &StreamPingParams::timeout_s)
                .unit("s")
                .range(0.01, 600)
                .description("wait for the last echoes after the last cloud");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Benchmark: publishes a LabeledPointCloud at a fixed rate, records the round trip of each echo");
        m.input<msg::LabeledPointCloud>("in").description("the echoed clouds");
        m.output<msg::LabeledPointCloud>("out").description("the clouds to echo");
        bindings().declare(m);
    }

    void onInit() override
    {
        results_ = smx_bench_stream_ping_results();
        StreamPingParams p;
        applyProperties(bindings(), p);
        periodS_ = 1.0 / p.rate_hz;
        count_ = p.count;
        settle_ = steadySeconds(p.settle_s);
        timeout_ = steadySeconds(p.timeout_s);
        fillCloud(cloud_, static_cast<uint32_t>(p.size.width), static_cast<uint32_t>(p.size.height));
        {
            std::lock_guard<std::mutex> lock(results_->mutex);
            results_->rttMs.assign(static_cast<size_t>(count_), -1.0);
        }
        out_.emplace(output<msg::LabeledPointCloud>("out"));
        in_.emplace(input<msg::LabeledPointCloud>("in"));
        in_->onMessage([this](const msg::LabeledPointCloud& m) { onEcho(m.header().stamp_ns()); });
        every(0.001, [this] { tick(); });
    }

  private:
    using Clock = std::chrono::steady_clock;

    void tick()
    {
        if (results_->done) return;
        const auto now = Clock::now();
        if (!started_) {
            if (out_->subscribers() == 0 || in_->publishers() == 0) return;
            if (matchedAt_ == Clock::time_point{}) matchedAt_ = now;
            if (now - matchedAt_ < settle_) return;
            started_ = true;
            start_ = now;
        }
        if (next_ < count_) {
            const auto due = start_ + steadySeconds(periodS_ * next_);
            if (now < due) return;
            // Stamped here (publish() keeps a stamp that is set), so that the echo, which keeps it
            // too, finds its cloud even when it comes back before publish() returned.
            const auto t0 = Clock::now();
            cloud_.header().stamp_ns(msg::nowNs());
            {
                std::lock_guard<std::mutex> lock(mutex_);
                pending_[cloud_.header().stamp_ns()] = {next_, t0};
            }
            const bool ok = out_->publish(cloud_);
            const auto t1 = Clock::now();
            std::lock_guard<std::mutex> lock(results_->mutex);
            results_->publishMsSum += std::chrono::duration<double, std::milli>(t1 - t0).count();
            ++results_->published;
            if (!ok) results_->publishFailed = true;
            lastSend_ = t1;
            ++next_;
            return;
        }
        std::lock_guard<std::mutex> lock(mutex_);
        if (pending_.empty() || now - lastSend_ > timeout_) results_->done = true;
    }

    void onEcho(int64_t stamp)
    {
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = pending_.find(stamp);
        if (it == pending_.end()) return;
        {
            std::lock_guard<std::mutex> rl(results_->mutex);
            results_->rttMs[static_cast<size_t>(it->second.first)] =
                std::chrono::duration<double, std::milli>(now - it->second.second).count();
        }
        pending_.erase(it);
    }

    StreamPingResults* results_ = nullptr;
    std::optional<Output<msg::LabeledPointCloud>> out_;
    std::optional<Input<msg::LabeledPointCloud>> in_;
    msg::LabeledPointCloud cloud_;
    double periodS_ = 0.2;
    int64_t count_ = 0;
    Clock::duration settle_{}, timeout_{};
    Clock::time_point matchedAt_{}, start_{}, lastSend_{};
    bool started_ = false;
    int64_t next_ = 0; // index of the next cloud to send
    std::mutex mutex_;
    std::map<int64_t, std::pair<int64_t, Clock::time_point>> pending_; // stamp -> (index, sent at)
};

} // namespace smx::bench

SMX_REGISTER_COMPONENT(smx::bench::BenchStreamPing, "BenchStreamPing")
