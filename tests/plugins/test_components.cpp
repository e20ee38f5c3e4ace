// Test-only components: one that fails where it is told to.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <chrono>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <thread>

namespace smx::testing {

class Thrower : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Throws in the lifecycle hook or callback named by fail_in (for tests)");
        m.input<msg::Payload>("in").optional().description("messages; fail_in: callback throws on the first");
        m.output<msg::Payload>("out").description("publishes each message it got, unless it failed");
        m.enumeration("fail_in", "connect", {"none", "init", "connect", "callback", "exit"})
            .description("where to throw");
    }

    void onInit() override
    {
        failIn_ = property<std::string>("fail_in");
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            if (failIn_ == "callback") throw std::runtime_error("thrown in the input callback");
            copy_ = m;
            out_->publish(copy_);
        });
        if (failIn_ == "init") throw std::runtime_error("thrown in onInit");
    }
    void onConnect() override
    {
        if (failIn_ == "connect") throw std::runtime_error("thrown in onConnect");
    }
    void onExit() override
    {
        if (failIn_ == "exit") throw std::runtime_error("thrown in onExit");
    }

  private:
    std::string failIn_;
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
};

// Blocks in its input callback, as a component stuck in a driver call or a deadlock would.
class Blocker : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Relays Payloads; its callback blocks for block_s on message block_on (for watchdog tests)");
        m.input<msg::Payload>("in").description("messages");
        m.output<msg::Payload>("out").description("each message, once the callback returns");
        m.property("block_on", 10).range(1, 1e9).description("the message (counted from 1) whose callback blocks");
        m.property("block_s", 3600.0).unit("s").range(0, 86400).description("how long it blocks");
    }

    void onInit() override
    {
        blockOn_ = property<int64_t>("block_on");
        blockS_ = property<double>("block_s");
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            if (++received_ == blockOn_) {
                log().info("blocking for {} s in the callback of message {}", blockS_, received_);
                std::this_thread::sleep_for(std::chrono::duration<double>(blockS_));
            }
            setMetric("received", std::to_string(received_));
            copy_ = m;
            out_->publish(copy_);
        });
    }

  private:
    int64_t blockOn_ = 10, received_ = 0;
    double blockS_ = 0;
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
};

// Reads every cloud twice, by onView on input `view` and by onMessage on input `copy` (on the same
// topic, or `view` behind a LoanRelay), and compares what the two saw for each stamp (Input::onView).
class CloudViewCheck : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Compares clouds taken with onView against the same clouds taken with onMessage");
        m.input<msg::PointCloud>("view").description("clouds, read as views");
        m.input<msg::PointCloud>("copy").description("the same clouds, read as copies");
        m.property("work_s", 0.0).unit("s").range(0, 60).dynamic().description("time spent in each view callback, after reading it");
    }

    void onInit() override
    {
        input<msg::PointCloud>("view").onView([this](const CloudView& v) {
            const uint64_t sum = checksum(v.width, v.height, v.xyz, v.rgb);
            viewsZeroCopy_ += v.zeroCopy;
            ++views_;
            if (v.intact()) compare(v.header->stamp_ns(), sum, viewSums_, copySums_);  // else a torn read: not compared
            std::this_thread::sleep_for(std::chrono::duration<double>(property<double>("work_s")));
            setMetric("views", std::to_string(views_));
            setMetric("views_zero_copy", std::to_string(viewsZeroCopy_));
        });
        input<msg::PointCloud>("copy").onMessage([this](const msg::PointCloud& m) {
            compare(m.header().stamp_ns(), checksum(m.width(), m.height(), m.xyz().data(), m.rgb().data()), copySums_,
                    viewSums_);
        });
    }

  private:
    static uint64_t checksum(uint32_t w, uint32_t h, const float* xyz, const uint8_t* rgb)
    {
        const size_t n = size_t{w} * h;
        uint64_t sum = 1469598103934665603ull ^ n;
        for (size_t i = 0; i < 3 * n; ++i) {
            uint32_t bits;
            std::memcpy(&bits, xyz + i, sizeof bits);
            sum = (sum ^ bits) * 1099511628211ull;
            sum = (sum ^ rgb[i]) * 1099511628211ull;
        }
        return sum;
    }

    // A sum for the cloud stamped `stamp` from one side: compared with the other side's when it has one.
    void compare(int64_t stamp, uint64_t sum, std::map<int64_t, uint64_t>& mine, std::map<int64_t, uint64_t>& other)
    {
        if (auto it = other.find(stamp); it != other.end()) {
            ++(it->second == sum ? compared_ : mismatches_);
            other.erase(it);
            setMetric("compared", std::to_string(compared_));
            setMetric("mismatches", std::to_string(mismatches_));
        } else {
            mine[stamp] = sum;
            while (mine.size() > 64) mine.erase(mine.begin());
        }
    }

    uint64_t views_ = 0, viewsZeroCopy_ = 0, compared_ = 0, mismatches_ = 0;
    std::map<int64_t, uint64_t> viewSums_, copySums_;
};

// Republishes every PointCloud, taken as a view, from a loan of its output (Output::loan), stamp and
// frame kept: the cloud is copied once, into the loan.
class LoanRelay : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Republishes each PointCloud from a loan of its output (for tests of Output::loan)");
        m.input<msg::PointCloud>("in").description("clouds");
        m.output<msg::PointCloud>("out").description("the same clouds");
        m.property("discard", 0).range(0, 100).dynamic().description(
            "loans taken and let go unpublished before each relayed cloud (each goes back to the writer)");
    }

    void onInit() override
    {
        out_.emplace(output<msg::PointCloud>("out"));
        input<msg::PointCloud>("in").onView([this](const CloudView& v) {
            for (int64_t i = property<int64_t>("discard"); i > 0; --i) {
                CloudLoan dropped = out_->loan(v.width, v.height);
                dropped.xyz()[0] = 0;  // touched, then discarded when it goes out of scope
            }
            CloudLoan loan = out_->loan(v.width, v.height);
            std::memcpy(loan.xyz(), v.xyz, 3 * v.points() * sizeof(float));
            std::memcpy(loan.rgb(), v.rgb, 3 * v.points());
            loan.frameId = v.header->frame_id();
            loan.stampNs = v.header->stamp_ns();
            if (!v.intact()) {
                // Overwritten while copied (a first callback slow with page faults): not relayed torn.
                setMetric("torn", std::to_string(++torn_));
                return;
            }
            loansZeroCopy_ += loan.zeroCopy();
            if (!out_->publish(loan)) throw std::runtime_error("publish of a loan failed");
            setMetric("relayed", std::to_string(++relayed_));
            setMetric("loans_zero_copy", std::to_string(loansZeroCopy_));
        });
    }

  private:
    std::optional<Output<msg::PointCloud>> out_;
    uint64_t relayed_ = 0, loansZeroCopy_ = 0, torn_ = 0;
};

}  // namespace smx::testing

SMX_REGISTER_COMPONENT(smx::testing::Thrower, "Thrower")
SMX_REGISTER_COMPONENT(smx::testing::Blocker, "Blocker")
SMX_REGISTER_COMPONENT(smx::testing::CloudViewCheck, "CloudViewCheck")
SMX_REGISTER_COMPONENT(smx::testing::LoanRelay, "LoanRelay")
