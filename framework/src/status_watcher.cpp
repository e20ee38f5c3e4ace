#include <smx/status_watcher.h>

#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace smx {

StatusWatcher::StatusWatcher(dds::Participant& participant) : participant_(participant)
{
    reader_ = participant_.createReader(dds::kStatusTopic, msg::typeOf<msg::ComponentStatus>(),
                                        dds::kStatusReaderProfile, this);
}

StatusWatcher::~StatusWatcher()
{
    reader_->set_listener(nullptr);
    participant_.deleteReader(reader_);
}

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

void StatusWatcher::on_data_available(dds::fdds::DataReader* reader)
{
    msg::ComponentStatus s;
    dds::fdds::SampleInfo info;
    while (reader->take_next_sample(&s, &info) == dds::ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data) continue;
        std::function<void(const msg::ComponentStatus&)> cb;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            // The newest by stamp: besides a component's host, smx run says "failed" for a host that
            // died, and a late joiner gets both writers' last samples in no particular order.
            auto it = latest_.find(s.component_name());
            if (it != latest_.end() && it->second.header().stamp_ns() > s.header().stamp_ns()) continue;
            latest_[s.component_name()] = s;
            cb = callback_;
        }
        cv_.notify_all();
        if (cb) cb(s);
    }
}

}  // namespace smx
