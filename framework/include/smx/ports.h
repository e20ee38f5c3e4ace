// Typed ports. The host owns the DDS readers and writers (PortImpl); a component holds typed
// handles to them, so that its instance can be replaced without touching DDS.
#pragma once

#include <smx/msg/registry.h>

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace smx {

namespace msg {
class PointCloud;
class LabeledPointCloud;
}  // namespace msg

// A received PointCloud or LabeledPointCloud without a copy (Input::onView). On the zero-copy path
// (same machine, unless SMX_ZERO_COPY=off) it points into the writer's shared memory; otherwise into the
// port's deserialized sample. Valid only during the callback.
struct CloudView
{
    const msg::Header* header = nullptr;
    uint32_t width = 0;
    uint32_t height = 0;
    const float* xyz = nullptr;        // 3 per point (NaN: no depth)
    const uint8_t* rgb = nullptr;      // 3 per point
    const uint32_t* labels = nullptr;  // 1 per point; nullptr for a PointCloud
    bool zeroCopy = false;             // points into the writer's shared memory
    size_t points() const { return size_t{width} * height; }
    // False once the writer has reused the shared sample (always true off the zero-copy path): a
    // callback that copies the view can ask afterwards whether what it copied is whole.
    bool intact() const { return !check_ || check_(token_); }

    // For the port that lends the sample.
    const void* token_ = nullptr;
    bool (*check_)(const void*) = nullptr;
};

// Copies of clouds' points (issue 28 item 5). Every place in the ports and in the components of the
// main flow that copies the points of a PointCloud or LabeledPointCloud (xyz, rgb or labels of all its
// points, in one piece) counts it here: the topic the cloud travels on, what copied it (`where`:
// "<who>: <from> -> <to>") and the cloud's header stamp, so that a test can follow one cloud's copies
// on its way. Per process, always on (a mutex and a ring entry per copy of megabytes); the newest
// kCloudCopiesKept are kept.
struct CloudCopy
{
    std::string topic;
    std::string where;
    int64_t stamp = 0;
    size_t points = 0;
};
inline constexpr size_t kCloudCopiesKept = 4096;
void countCloudCopy(const std::string& topic, const std::string& where, size_t points, int64_t stamp);
std::vector<CloudCopy> cloudCopies();  // oldest first
void resetCloudCopies();

// Whether the components of the main flow take clouds by view and send them from loans (Input::onView,
// Output::loan): yes unless $SMX_CLOUD_VIEWS is "off" (the copying path as it was, for comparison:
// smx_bench_perception runs both). Read each time it is called (components read it in onInit).
bool cloudViewsOn();

class PortImpl;

// A PointCloud or LabeledPointCloud to fill in place and publish (Output::loan): on the zero-copy
// path a sample in the writer's shared memory, so that publishing it copies nothing; otherwise a
// sample of the port's message type. Publish it, or let it go (which discards it), before the
// component returns from the callback or timer that took it. Move-only.
class CloudLoan
{
  public:
    CloudLoan() = default;
    CloudLoan(CloudLoan&& o) noexcept { *this = std::move(o); }
    CloudLoan& operator=(CloudLoan&& o) noexcept;
    CloudLoan(const CloudLoan&) = delete;
    CloudLoan& operator=(const CloudLoan&) = delete;
    ~CloudLoan() { release(); }

    explicit operator bool() const { return port_ != nullptr; }
    uint32_t width() const { return width_; }
    uint32_t height() const { return height_; }
    size_t points() const { return size_t{width_} * height_; }
    float* xyz() { return xyz_; }        // 3 per point, not initialized
    uint8_t* rgb() { return rgb_; }      // 3 per point, not initialized
    uint32_t* labels() { return labels_; }  // 1 per point, not initialized; nullptr for a PointCloud
    bool zeroCopy() const { return zeroCopy_; }
    // The header's source and seq are the port's; its stamp, when left 0, the time of publish().
    std::string frameId;
    int64_t stampNs = 0;

    // For the port (PortImpl) that lends it.
    struct Fields
    {
        void* handle = nullptr;
        float* xyz = nullptr;
        uint8_t* rgb = nullptr;
        uint32_t* labels = nullptr;
        bool zeroCopy = false;
    };
    CloudLoan(PortImpl* port, uint32_t width, uint32_t height, const Fields& f)
        : port_(port), handle_(f.handle), width_(width), height_(height), xyz_(f.xyz), rgb_(f.rgb),
          labels_(f.labels), zeroCopy_(f.zeroCopy) {}
    void* handle() const { return handle_; }
    // Forgets the sample (published or discarded by the port).
    void reset()
    {
        port_ = nullptr;
        handle_ = nullptr;
    }

  private:
    void release();

    PortImpl* port_ = nullptr;
    void* handle_ = nullptr;
    uint32_t width_ = 0, height_ = 0;
    float* xyz_ = nullptr;
    uint8_t* rgb_ = nullptr;
    uint32_t* labels_ = nullptr;
    bool zeroCopy_ = false;
};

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
    // Inputs of PointCloud or LabeledPointCloud: the callback gets a view instead (replaces the
    // sample callback, as that one replaces this).
    virtual void setViewCallback(std::function<void(const CloudView&)> cb) = 0;
    // Outputs of PointCloud or LabeledPointCloud: a cloud of width x height points to fill in place,
    // published by publishLoan (which resets it) or given back by discardLoan.
    virtual CloudLoan loan(uint32_t width, uint32_t height) = 0;
    virtual bool publishLoan(CloudLoan& loan) = 0;
    virtual void discardLoan(CloudLoan& loan) noexcept = 0;
};

inline CloudLoan& CloudLoan::operator=(CloudLoan&& o) noexcept
{
    if (this != &o) {
        release();
        port_ = o.port_;
        handle_ = o.handle_;
        width_ = o.width_;
        height_ = o.height_;
        xyz_ = o.xyz_;
        rgb_ = o.rgb_;
        labels_ = o.labels_;
        zeroCopy_ = o.zeroCopy_;
        frameId = std::move(o.frameId);
        stampNs = o.stampNs;
        o.port_ = nullptr;
        o.handle_ = nullptr;
    }
    return *this;
}

inline void CloudLoan::release()
{
    if (port_) port_->discardLoan(*this);
    port_ = nullptr;
    handle_ = nullptr;
}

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
    // Clouds only: `cb` gets a view of each received cloud instead of a copy of it (on the zero-copy
    // path, 5.8 MB less to copy per VGA labeled cloud). The view is valid during the callback only.
    // Its writer keeps 3 samples in shared memory: a callback still reading when the writer has
    // published 3 newer ones reads a sample being overwritten. The port detects that afterwards,
    // counts it as invalid kind "overwritten while read" and logs the first; callbacks slower than
    // 3 frames of their writer should take onMessage's copy.
    void onView(std::function<void(const CloudView&)> cb)
    {
        static_assert(std::is_same_v<T, msg::PointCloud> || std::is_same_v<T, msg::LabeledPointCloud>,
                      "onView() is for inputs of PointCloud or LabeledPointCloud");
        impl_->setViewCallback(std::move(cb));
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
    // Clouds only: a cloud of width x height points to fill in place and publish(loan) (on the
    // zero-copy path the writer's shared sample, so that publishing copies nothing). Its xyz, rgb
    // and labels are not initialized: every point must be written.
    CloudLoan loan(uint32_t width, uint32_t height)
    {
        static_assert(std::is_same_v<T, msg::PointCloud> || std::is_same_v<T, msg::LabeledPointCloud>,
                      "loan() is for outputs of PointCloud or LabeledPointCloud");
        return impl_->loan(width, height);
    }
    // Publishes a loan of this port and empties it; false (the loan gone all the same) on failure.
    bool publish(CloudLoan& loan) { return impl_->publishLoan(loan); }
    const std::string& topic() const { return impl_->topic(); }
    int subscribers() const { return impl_->matched(); }

  private:
    PortImpl* impl_;
};

}  // namespace smx
