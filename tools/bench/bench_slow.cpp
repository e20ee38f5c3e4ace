// BenchSlowConsumer: takes a second (work_s) over every PointCloud, as a consumer far slower than its
// sensor; counts what it got and the clouds it never saw (gaps in header.seq).
#include <smx/component.h>

#include <smx/msg/types.h>

#include <chrono>
#include <thread>

namespace smx::bench {

class BenchSlowConsumer : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Benchmark: spends work_s on each PointCloud; logs received and skipped clouds");
        m.input<msg::PointCloud>("in").description("clouds (a fast stream)");
        m.property("work_s", 1.0).unit("s").range(0, 60).description("time spent on each cloud");
    }

    void onInit() override
    {
        workS_ = property<double>("work_s");
        input<msg::PointCloud>("in").onMessage([this](const msg::PointCloud& m) {
            if (lastSeq_ && m.header().seq() > lastSeq_ + 1) skipped_ += m.header().seq() - lastSeq_ - 1;
            lastSeq_ = m.header().seq();
            ++received_;
            setMetric("received", std::to_string(received_));
            setMetric("skipped", std::to_string(skipped_));
            log().info("received {} ({}x{}, seq {}), skipped {}", received_, m.width(), m.height(), lastSeq_, skipped_);
            std::this_thread::sleep_for(std::chrono::duration<double>(workS_));
        });
    }

  private:
    double workS_ = 1;
    uint64_t received_ = 0, skipped_ = 0, lastSeq_ = 0;
};

}  // namespace smx::bench

SMX_REGISTER_COMPONENT(smx::bench::BenchSlowConsumer, "BenchSlowConsumer")
