#include <smx/executor.h>

#include <future>
#include <memory>
#include <pthread.h>

namespace smx {

Executor::Executor(std::string name) : name_(std::move(name)), thread_([this] { loop(); })
{
    pthread_setname_np(thread_.native_handle(), name_.substr(0, 15).c_str());
}

Executor::~Executor() { stop(); }

void Executor::post(std::function<void()> task)
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (stopping_) return;
        tasks_.push_back(std::move(task));
    }
    cv_.notify_one();
}

TimerId Executor::every(std::chrono::nanoseconds period, std::function<void()> task)
{
    std::lock_guard<std::mutex> lock(mutex_);
    TimerId id = nextTimer_++;
    timers_[id] = Timer{std::chrono::steady_clock::now() + period, period, std::move(task)};
    cv_.notify_one();
    return id;
}

void Executor::cancel(TimerId id)
{
    std::lock_guard<std::mutex> lock(mutex_);
    timers_.erase(id);
}

void Executor::runSync(const std::function<void()>& task)
{
    if (onThread()) {
        task();
        return;
    }
    // The promise lives in the task: if the task is dropped by stop(), the future sees a broken promise.
    auto done = std::make_shared<std::promise<void>>();
    auto future = done->get_future();
    post([done = std::move(done), &task] {
        try {
            task();
            done->set_value();
        } catch (...) {
            done->set_exception(std::current_exception());
        }
    });
    try {
        future.get();
    } catch (const std::future_error&) {
        // dropped by stop()
    }
}

bool Executor::idle()
{
    std::lock_guard<std::mutex> lock(mutex_);
    return tasks_.empty() && !running_;
}

void Executor::stop()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        timers_.clear();
    }
    cv_.notify_one();
    if (thread_.joinable() && !onThread()) thread_.join();
}

void Executor::loop()
{
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stopping_) {
        if (!tasks_.empty()) {
            auto task = std::move(tasks_.front());
            tasks_.pop_front();
            running_ = true;
            lock.unlock();
            task();
            lock.lock();
            running_ = false;
            continue;
        }
        auto now = std::chrono::steady_clock::now();
        auto due = timers_.end();
        for (auto it = timers_.begin(); it != timers_.end(); ++it) {
            if (due == timers_.end() || it->second.next < due->second.next) due = it;
        }
        if (due == timers_.end()) {
            cv_.wait(lock);
        } else if (due->second.next <= now) {
            auto task = due->second.task;
            // Fixed rate; after a long stall, skip the missed ticks rather than bursting.
            due->second.next += due->second.period;
            if (due->second.next < now) due->second.next = now + due->second.period;
            running_ = true;
            lock.unlock();
            task();
            lock.lock();
            running_ = false;
        } else {
            cv_.wait_until(lock, due->second.next);
        }
    }
    tasks_.clear();
}

}  // namespace smx
