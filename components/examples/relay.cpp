// Relay: republishes every Payload it receives, keeping the original stamp.
#include <smx/component.h>

#include <smx/msg/types.h>

namespace smx::examples {

class Relay : public Component
{
  public:
    static void describe(ManifestBuilder& m)
    {
        m.description("Republishes every Payload it receives (stamp kept, so latency is end to end)");
        m.input<msg::Payload>("in").description("messages to relay");
        m.output<msg::Payload>("out").description("the same messages, with the relay's sequence numbers");
    }

    void onInit() override
    {
        out_.emplace(output<msg::Payload>("out"));
        input<msg::Payload>("in").onMessage([this](const msg::Payload& m) {
            copy_ = m;
            out_->publish(copy_);
        });
    }

  private:
    std::optional<Output<msg::Payload>> out_;
    msg::Payload copy_;
};

}  // namespace smx::examples

SMX_REGISTER_COMPONENT(smx::examples::Relay, "Relay")
