// Follows smx/monitor/status: the latest ComponentStatus of every component on the domain.
// Used by `smx run`, the tests and the benchmarks; any DDS participant can do the same.
#pragma once

#include <smx/any_topic.h>

#include <smx/msg/types.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace smx {

class StatusWatcher
{
  public:
    using Statuses = std::map<std::string, msg::ComponentStatus>;

    explicit StatusWatcher(Client& client);
    explicit StatusWatcher(dds::Participant& participant);
    ~StatusWatcher();

    // Called on a DDS thread for every status received.
    void onStatus(std::function<void(const msg::ComponentStatus&)> cb);
    Statuses latest() const;
    // Waits until `pred(latest())` holds; false on timeout.
    bool waitFor(const std::function<bool(const Statuses&)>& pred, std::chrono::milliseconds timeout) const;

  private:
    void receive(const msg::ComponentStatus& s);

    mutable std::mutex mutex_;
    mutable std::condition_variable cv_;
    Statuses latest_;
    std::function<void(const msg::ComponentStatus&)> callback_;
    std::unique_ptr<Reader<msg::ComponentStatus>> reader_;  // last: its callback uses the above
};

}  // namespace smx
