// Test-only builds of a "Relay" for hot-swap tests, outside the plugin path:
//   libsmx_swap_relay.so              relays like the example Relay, counts what it relayed and
//                                     carries the count across swaps (saveState/restoreState);
//   libsmx_swap_test_components.so    the same code built with SMX_SWAP_FAIL_IN_CONNECT: throws
//                                     in onConnect, so a swap to it must leave the old instance.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <stdexcept>
#include <string>

namespace smx::testing {

class SwapRelay : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Relay for hot-swap tests: relays Payloads, metric `relayed` counts them across swaps");
        m.input<msg::Payload>("in").qos("smx_reader_deep").description("messages to relay");
        m.output<msg::Payload>("out").qos("smx_writer_deep").description("the same messages");
        m.property("wait_for_subscribers", 0).range(0, 1000).description("accepted for compatibility; unused");
        m.property("buffer", 1000).range(1, 1000000).description("accepted for compatibility; unused");
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            copy_ = m;
            if (out_->publish(copy_)) ++relayed_;
            setMetric("relayed", std::to_string(relayed_));
        });
        setMetric("variant", SMX_PLUGIN_LIBRARY);
    }
    void onConnect() override
    {
#ifdef SMX_SWAP_FAIL_IN_CONNECT
        throw std::runtime_error("thrown in onConnect by " SMX_PLUGIN_LIBRARY);
#endif
    }
    std::string saveState() override { return std::to_string(relayed_); }
    void restoreState(const std::string& state) override { relayed_ = std::stoull(state); }

  private:
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
    uint64_t relayed_ = 0;
};

}  // namespace smx::testing

SMX_REGISTER_COMPONENT(smx::testing::SwapRelay, "Relay")
