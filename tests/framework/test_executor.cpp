// The per-component executor: order, timers, stop.
#include <smx/executor.h>

#include <catch2/catch.hpp>

#include <atomic>
#include <thread>
#include <vector>

using namespace std::chrono_literals;

TEST_CASE("executor runs posted tasks in order on its own thread")
{
    smx::Executor ex("unit");
    std::vector<int> order;
    std::thread::id where;
    for (int i = 0; i < 100; ++i) ex.post([&order, i] { order.push_back(i); });
    ex.runSync([&] { where = std::this_thread::get_id(); });
    CHECK(where != std::this_thread::get_id());
    REQUIRE(order.size() == 100);
    for (int i = 0; i < 100; ++i) CHECK(order[i] == i);
}

TEST_CASE("executor timers fire repeatedly until cancelled, stop drops what is queued")
{
    smx::Executor ex("unit");
    std::atomic<int> ticks{0};
    auto id = ex.every(5ms, [&] { ++ticks; });
    std::this_thread::sleep_for(100ms);
    ex.cancel(id);
    int atCancel = ticks;
    CHECK(atCancel >= 3);
    std::this_thread::sleep_for(30ms);
    CHECK(ticks - atCancel <= 1);
    ex.stop();
    bool ran = false;
    ex.post([&] { ran = true; });
    ex.runSync([&] { ran = true; });  // returns at once on a stopped executor
    CHECK_FALSE(ran);
}

TEST_CASE("runSync propagates the task's exception")
{
    smx::Executor ex("unit");
    CHECK_THROWS_WITH(ex.runSync([] { throw std::runtime_error("inside"); }), "inside");
}
