// Typed ports. The host owns the DDS readers and writers (PortImpl); a component holds typed
// handles to them, so that its instance can be replaced without touching DDS.
#pragma once

#include <smx/msg/registry.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace smx {

// Host-side port, type-erased. Implemented in the host.
class PortImpl
{
  public:
    virtual ~PortImpl() = default;
    virtual const std::string& name() const = 0;
    virtual const std::string& topic() const = 0;
    virtual const msg::MessageType& type() const = 0;
    virtual bool isInput() const = 0;
    // Matched remote endpoints (writers for an input, readers for an output).
    virtual int matched() const = 0;
    // Outputs: fills in the header's source, seq and (when 0) stamp, then writes. False on failure.
    virtual bool publish(void* sample) = 0;
    // Inputs: the callback runs on the component's thread with a sample of type().
    virtual void setCallback(std::function<void(const void*)> cb) = 0;
};

template <class T>
class Input
{
  public:
    explicit Input(PortImpl& impl) : impl_(&impl) {}
    // `cb` runs on the component's thread, once per received sample, in order.
    void onMessage(std::function<void(const T&)> cb)
    {
        impl_->setCallback([cb = std::move(cb)](const void* p) { cb(*static_cast<const T*>(p)); });
    }
    const std::string& topic() const { return impl_->topic(); }
    int publishers() const { return impl_->matched(); }

  private:
    PortImpl* impl_;
};

template <class T>
class Output
{
  public:
    explicit Output(PortImpl& impl) : impl_(&impl) {}
    // Sets header().source and header().seq, and header().stamp_ns when it is 0, then publishes.
    bool publish(T& m) { return impl_->publish(&m); }
    const std::string& topic() const { return impl_->topic(); }
    int subscribers() const { return impl_->matched(); }

  private:
    PortImpl* impl_;
};

}  // namespace smx
