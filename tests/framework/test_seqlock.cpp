// The seqlock of plain samples (framework/src/seqlock.h) on plain memory: a reader racing a writer
// that refills one buffer keeps only whole fills, and generations grow with every fill.
#include "seqlock.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <cstring>
#include <thread>
#include <vector>

using namespace smx::detail;

namespace {

struct Sample
{
    uint64_t generation = 0;
    uint32_t words[1 << 16];  // a fill writes one value into every word
};

}  // namespace

TEST_CASE("seqlock: a reader racing the writer of one sample keeps only whole fills and sees the torn ones")
{
    auto s = std::make_unique<Sample>();
    std::atomic<bool> stop{false};
    std::thread writer([&] {
        for (uint32_t k = 1; !stop; ++k) {
            beginFill(s->generation);
            for (uint32_t& w : s->words) __atomic_store_n(&w, k, __ATOMIC_RELAXED);
            endFill(s->generation);
            // Pauses after two fills of three: readers then get whole ones too.
            const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(k % 3 ? 80 : 0);
            while (std::chrono::steady_clock::now() < until) {
            }
        }
    });
    std::vector<uint32_t> copy(std::size(s->words));
    size_t kept = 0, refused = 0, tornKept = 0, tornSeen = 0;
    for (int i = 0; i < 50000 && (kept < 200 || refused < 200 || tornSeen < 20); ++i) {
        const uint64_t g = readBegin(s->generation);
        for (size_t i = 0; i < copy.size(); ++i) copy[i] = __atomic_load_n(&s->words[i], __ATOMIC_RELAXED);
        const bool whole = copy.front() == copy.back() &&
                           std::all_of(copy.begin(), copy.end(), [&](uint32_t v) { return v == copy.front(); });
        tornSeen += !whole;
        if (readEnd(s->generation, g)) {
            ++kept;
            tornKept += !whole;
        } else {
            ++refused;
        }
    }
    stop = true;
    writer.join();
    INFO("kept " << kept << ", refused " << refused << ", torn copies seen " << tornSeen);
    CHECK(tornKept == 0);
    CHECK(kept > 0);
    if (std::thread::hardware_concurrency() > 1) CHECK(tornSeen > 0);  // the race was there to be caught
    else WARN("one core: the writer and the reader seldom overlap");
}

TEST_CASE("seqlock: odd while filling, even and growing after, a discarded fill stays odd")
{
    uint64_t a = 0, b = 0;
    beginFill(a);
    CHECK(a % 2 == 1);
    CHECK_FALSE(readEnd(a, readBegin(a)));  // a reader never keeps a sample being filled
    endFill(a);
    CHECK(a % 2 == 0);
    const uint64_t first = a;
    CHECK(readEnd(a, readBegin(a)));
    beginFill(b);
    endFill(b);
    CHECK(b > first);  // growing over every sample of the process, whichever buffer
    const uint64_t begun = readBegin(a);
    beginFill(a);  // refilled while read
    CHECK_FALSE(readEnd(a, begun));
    CHECK(a % 2 == 1);  // discarded: stays odd
    beginFill(a);
    CHECK(a % 2 == 1);
    endFill(a);
    CHECK(a > b);
}
