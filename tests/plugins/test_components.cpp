// Test-only components: one that fails where it is told to.
#include <smx/component.h>

#include <smx/msg/types.h>

#include <stdexcept>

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

}  // namespace smx::testing

SMX_REGISTER_COMPONENT(smx::testing::Thrower, "Thrower")
