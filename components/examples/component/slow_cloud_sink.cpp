// SlowCloudSink: spends work_s on every PointCloud, as a consumer far slower than its camera; counts
// the clouds it got and those it never saw (gaps in header.seq: dropped by its bounded input queue).
// Used by the bounded-queue test (tests/integration/slow_consumer_bounded.yaml) and smx_bench_slow_consumer.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <chrono>
#include <thread>

namespace smx::examples {

struct SlowCloudSinkParams
{
    double work_s = 1.0;  // s spent on each cloud
};

class SlowCloudSink : public Component
{
  public:
    static const ParamBindings<SlowCloudSinkParams>& bindings()
    {
        return bindOnce<SlowCloudSinkParams>([](ParamBindings<SlowCloudSinkParams>& b) {
            b.bind("work_s", &SlowCloudSinkParams::work_s).unit("s").range(0, 3600).description("time spent on each cloud");
        });
    }

    static void describe(ManifestBuilder& m)
    {
        m.description("Spends work_s on each PointCloud; logs and counts (metrics) the clouds received and skipped");
        m.input<msg::PointCloud>("in").description("clouds (a fast stream)");
        bindings().declare(m);
    }

    void onInit() override
    {
        applyProperties(bindings(), p_);
        input<msg::PointCloud>("in").onMessage([this](const msg::PointCloud& m) {
            if (lastSeq_ && m.header().seq() > lastSeq_ + 1) skipped_ += m.header().seq() - lastSeq_ - 1;
            lastSeq_ = m.header().seq();
            ++received_;
            setMetric("received", std::to_string(received_));
            setMetric("skipped", std::to_string(skipped_));
            log().info("received {} ({}x{}, seq {}), skipped {}", received_, m.width(), m.height(), lastSeq_, skipped_);
            std::this_thread::sleep_for(std::chrono::duration<double>(p_.work_s));
        });
    }

  private:
    SlowCloudSinkParams p_;
    uint64_t received_ = 0, skipped_ = 0, lastSeq_ = 0;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::SlowCloudSink, "SlowCloudSink")
