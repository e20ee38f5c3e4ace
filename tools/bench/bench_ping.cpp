// BenchPing: publishes a LabeledPointCloud, waits for its echo, records the round trip, sends the
// next one; then (optionally) a pipelined burst for throughput. Results go to the PingResults of
// this plugin, which the benchmark reads (bench_common.h).
#include "bench_common.h"

#include <smx/component.h>

#include <chrono>
#include <cstring>
#include <optional>
#include <set>

SMX_BENCH_EXPORT_RESULTS(smx::bench::PingResults, smx_bench_ping_results)

namespace smx::bench {

struct PingParams
{
    int64_t samples = 100;   // round trips to measure
    int64_t warmup = 10;     // round trips before measuring
    CloudSize size;
    int64_t burst = 0;       // clouds in the pipelined burst after the round trips (0: none)
    int64_t window = 4;      // clouds in flight during the burst
    double timeout_s = 2.0;  // a sample without echo after this is lost
    bool no_copy = false;    // loans and onView instead of publish(msg) and onMessage
    double settle_s = 0.0;   // wait after the echo's reader matched before the first cloud
};

class BenchPing : public Component
{
  public:
    static const ParamBindings<PingParams>& bindings()
    {
        return bindOnce<PingParams>([](ParamBindings<PingParams>& b) {
            b.bind("samples", &PingParams::samples).range(1, 1e6).description("round trips to measure");
            b.bind("warmup", &PingParams::warmup).range(0, 1e6).description("round trips before measuring");
            b.include(cloudSizeBindings(), [](PingParams& p) -> CloudSize& { return p.size; });
            b.bind("burst", &PingParams::burst)
                .range(0, 1e6)
                .description("clouds in the pipelined burst after the round trips (0: none)");
            b.bind("window", &PingParams::window).range(1, 64).description("clouds in flight during the burst");
            b.bind("timeout_s", &PingParams::timeout_s)
                .unit("s")
                .range(0.01, 600)
                .description("a sample without echo after this is lost");
            b.bind("no_copy", &PingParams::no_copy)
                .description("publish each cloud from a loan (Output::loan) and take the echo with onView, not "
                             "publish(msg) and onMessage");
            b.bind("settle_s", &PingParams::settle_s)
                .unit("s")
                .range(0, 60)
                .description("wait this long after the echo's reader matched before the first cloud (past the "
                             "zero-copy path's first 2 s, in which a new reader also gets serialized samples)");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Benchmark: sends a LabeledPointCloud, waits for the echo, records the round trip, repeats");
        m.input<msg::LabeledPointCloud>("in").description("the echoed clouds");
        m.output<msg::LabeledPointCloud>("out").description("the clouds to echo");
        bindings().declare(m);
    }

    void onInit() override
    {
        results_ = smx_bench_ping_results();
        PingParams p;
        applyProperties(bindings(), p);
        samples_ = p.samples;
        warmup_ = p.warmup;
        burst_ = p.burst;
        window_ = static_cast<size_t>(p.window);
        timeout_ = steadySeconds(p.timeout_s);
        settle_ = steadySeconds(p.settle_s);
        fillCloud(cloud_, static_cast<uint32_t>(p.size.width), static_cast<uint32_t>(p.size.height));
        out_.emplace(output<msg::LabeledPointCloud>("out"));
        noCopy_ = p.no_copy;
        auto in = input<msg::LabeledPointCloud>("in");
        if (noCopy_)
            in.onView([this](const CloudView& v) { onEcho(v.header->stamp_ns()); });
        else
            in.onMessage([this](const msg::LabeledPointCloud& m) { onEcho(m.header().stamp_ns()); });
        // Starts the round trips once the echo's reader is matched, and detects lost samples.
        every(0.002, [this] { tick(); });
    }

  private:
    using Clock = std::chrono::steady_clock;
    enum class Phase { WaitMatch, RoundTrips, Burst, Done };

    void tick()
    {
        const auto now = Clock::now();
        switch (phase_) {
        case Phase::WaitMatch:
            if (out_->subscribers() == 0) break;
            if (matchedAt_ == Clock::time_point{}) matchedAt_ = now;
            if (now - matchedAt_ < settle_) break;
            phase_ = Phase::RoundTrips;
            send();
            break;
        case Phase::RoundTrips:
            if (now - sentAt_ <= timeout_) break;
            {
                std::lock_guard<std::mutex> lock(results_->mutex);
                (completed_ < warmup_ ? results_->warmupLost : results_->lost)++;
                if (results_->warmupLost + results_->lost > std::max<int64_t>(10, samples_ / 2)) {
                    results_->error = "too many round trips timed out";
                    finishLocked();
                    return;
                }
            }
            send();  // the same cloud again, with a new stamp
            break;
        case Phase::Burst:
            if (now - lastProgress_ > timeout_) finish();  // the rest is lost
            break;
        case Phase::Done: break;
        }
    }

    // The cloud filled into a loan: what a producer making its data in place does, so (as with
    // publish(cloud_) of the ready message) the time from the stamp on is the transport's.
    bool publishLoan()
    {
        CloudLoan loan = out_->loan(cloud_.width(), cloud_.height());
        std::memcpy(loan.xyz(), cloud_.xyz().data(), cloud_.xyz().size() * sizeof(float));
        std::memcpy(loan.rgb(), cloud_.rgb().data(), cloud_.rgb().size());
        std::memcpy(loan.labels(), cloud_.labels().data(), cloud_.labels().size() * sizeof(uint32_t));
        loan.frameId = cloud_.header().frame_id();
        loan.stampNs = msg::nowNs();
        cloud_.header().stamp_ns(loan.stampNs);  // the echo keeps it, so it identifies the reply
        return out_->publish(loan);
    }

    bool publish()
    {
        cloud_.header().stamp_ns(0);  // stamped by publish(); the echo keeps it, so it identifies the reply
        const auto t0 = Clock::now();
        const bool ok = noCopy_ ? publishLoan() : out_->publish(cloud_);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        std::lock_guard<std::mutex> lock(results_->mutex);
        results_->publishMsSum += ms;
        ++results_->publishCount;
        if (!ok) {
            results_->error = "publish failed";
            finishLocked();
            return false;
        }
        return true;
    }

    void send()
    {
        sentAt_ = Clock::now();
        if (publish()) awaited_ = cloud_.header().stamp_ns();
    }

    void onEcho(int64_t stamp)
    {
        const auto now = Clock::now();
        if (phase_ == Phase::RoundTrips) {
            if (stamp != awaited_) return;  // a late echo of a sample given up on
            if (completed_++ >= warmup_) {
                std::lock_guard<std::mutex> lock(results_->mutex);
                results_->rttMs.push_back(std::chrono::duration<double, std::milli>(now - sentAt_).count());
            }
            if (completed_ < warmup_ + samples_) {
                send();
            } else if (burst_ > 0) {
                phase_ = Phase::Burst;
                burstStart_ = lastProgress_ = Clock::now();
                fillWindow();
            } else {
                finish();
            }
        } else if (phase_ == Phase::Burst) {
            if (inFlight_.erase(stamp) == 0) return;
            ++burstReceived_;
            lastProgress_ = lastEcho_ = now;
            if (burstReceived_ == burst_) {
                finish();
            } else {
                fillWindow();
            }
        }
    }

    void fillWindow()
    {
        while (burstSent_ < burst_ && inFlight_.size() < window_ && phase_ == Phase::Burst) {
            if (!publish()) return;
            ++burstSent_;
            inFlight_.insert(cloud_.header().stamp_ns());
        }
    }

    void finish()
    {
        std::lock_guard<std::mutex> lock(results_->mutex);
        finishLocked();
    }

    // Called with results_->mutex held.
    void finishLocked()
    {
        phase_ = Phase::Done;
        results_->burstSent = static_cast<int>(burstSent_);
        results_->burstReceived = static_cast<int>(burstReceived_);
        results_->burstSeconds = burstReceived_ ? std::chrono::duration<double>(lastEcho_ - burstStart_).count() : 0;
        results_->done = true;
        results_->cv.notify_all();
    }

    PingResults* results_ = nullptr;
    std::optional<Output<msg::LabeledPointCloud>> out_;
    msg::LabeledPointCloud cloud_;
    bool noCopy_ = false;
    int64_t samples_ = 0, warmup_ = 0, burst_ = 0;
    size_t window_ = 1;
    Clock::duration timeout_{};
    Clock::duration settle_{};
    Clock::time_point matchedAt_{};
    Phase phase_ = Phase::WaitMatch;
    Clock::time_point sentAt_, burstStart_, lastProgress_, lastEcho_;
    int64_t awaited_ = -1;
    int64_t completed_ = 0;
    int64_t burstSent_ = 0, burstReceived_ = 0;
    std::set<int64_t> inFlight_;
};

}  // namespace smx::bench

SMX_REGISTER_COMPONENT(smx::bench::BenchPing, "BenchPing")
