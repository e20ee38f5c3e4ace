// One thread that runs a component's callbacks and timers in order.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>

namespace smx {

using TimerId = uint64_t;

class Executor
{
  public:
    explicit Executor(std::string name);
    ~Executor();
    Executor(const Executor&) = delete;
    Executor& operator=(const Executor&) = delete;

    void post(std::function<void()> task);
    // Runs `task` every `period`, first after one period. Timers are cancelled by cancel() or stop().
    TimerId every(std::chrono::nanoseconds period, std::function<void()> task);
    void cancel(TimerId id);
    // Runs `task` on the executor and waits for it (runs inline when called on the executor).
    void runSync(const std::function<void()>& task);
    // Finishes the running task, drops queued ones and timers, joins the thread. Idempotent.
    void stop();
    bool onThread() const { return std::this_thread::get_id() == thread_.get_id(); }
    // No task queued and none running (timers not due yet do not count).
    bool idle();

  private:
    struct Timer
    {
        std::chrono::steady_clock::time_point next;
        std::chrono::nanoseconds period;
        std::function<void()> task;
    };
    void loop();

    std::string name_;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<std::function<void()>> tasks_;
    std::map<TimerId, Timer> timers_;
    TimerId nextTimer_ = 1;
    bool stopping_ = false;
    bool running_ = false;  // a task or timer runs now (under mutex_)
    std::thread thread_;
};

}  // namespace smx
