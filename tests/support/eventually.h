// Waits for a condition instead of for a time: the tests' one polling loop.
#pragma once

#include <chrono>
#include <thread>

namespace smx::test {

// True as soon as p() is (polled every 10 ms), false if it still is not after `timeout`.
template <class Pred> bool eventually(Pred p, std::chrono::milliseconds timeout = std::chrono::seconds(30))
{
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (p()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return p();
}

} // namespace smx::test
