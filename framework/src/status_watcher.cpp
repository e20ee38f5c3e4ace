#include <smx/status_watcher.h>

#include <smx/client.h>

namespace smx {

StatusWatcher::StatusWatcher(Client& client) : StatusWatcher(client.participant()) {}

StatusWatcher::StatusWatcher(dds::Participant& participant)
{
    reader_ = std::make_unique<Reader<msg::ComponentStatus>>(
        participant, dds::kStatusTopic, [this](const msg::ComponentStatus& s) { receive(s); },
        dds::kStatusReaderProfile);
}

StatusWatcher::~StatusWatcher() { reader_.reset(); }

void StatusWatcher::onStatus(std::function<void(const msg::ComponentStatus&)> cb)
{
    std::lock_guard<std::mutex> lock(mutex_);
    callback_ = std::move(cb);
}

StatusWatcher::Statuses StatusWatcher::latest() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
}

bool StatusWatcher::waitFor(const std::function<bool(const Statuses&)>& pred, std::chrono::milliseconds timeout) const
{
    std::unique_lock<std::mutex> lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return pred(latest_); });
}

void StatusWatcher::receive(const msg::ComponentStatus& s)
{
    std::function<void(const msg::ComponentStatus&)> cb;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        // The newest by stamp: besides a component's host, smx run says "failed" for a host that
        // died, and a late joiner gets both writers' last samples in no particular order.
        auto it = latest_.find(s.component_name());
        if (it != latest_.end() && it->second.header().stamp_ns() > s.header().stamp_ns()) return;
        latest_[s.component_name()] = s;
        cb = callback_;
    }
    cv_.notify_all();
    if (cb) cb(s);
}

}  // namespace smx
