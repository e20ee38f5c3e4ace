// The seqlock of plain samples (PlainHeader::generation, private to the framework). Data sharing
// alone cannot tell a reader that the writer is refilling a sample the reader still holds: Fast DDS
// marks the reuse only once the new sample is written. So the writer makes the generation odd
// before it fills a sample and gives it an even one, greater than every earlier one of this
// process, once the sample is complete; a reader reads it before and after it reads the sample and
// keeps what it read only when both reads give the same even number. The generation lives in
// memory shared between processes: it is accessed through the compiler's atomic builtins.
#pragma once

#include <atomic>
#include <cstdint>

namespace smx::detail {

// Before the first byte of a fill.
inline void beginFill(uint64_t& generation)
{
    const uint64_t g = __atomic_load_n(&generation, __ATOMIC_RELAXED);
    __atomic_store_n(&generation, (g + 1) | 1, __ATOMIC_RELAXED);
    __atomic_thread_fence(__ATOMIC_RELEASE);  // odd before any byte of the fill
}

// After the last byte of a fill: an even generation, greater than every earlier one of this process.
inline void endFill(uint64_t& generation)
{
    static std::atomic<uint64_t> next{1};
    __atomic_store_n(&generation, 2 * next.fetch_add(1), __ATOMIC_RELEASE);
}

// Before the first byte read; what readEnd is given.
inline uint64_t readBegin(const uint64_t& generation) { return __atomic_load_n(&generation, __ATOMIC_ACQUIRE); }

// After the last byte read: whether what was read since readBegin is one whole fill.
inline bool readEnd(const uint64_t& generation, uint64_t begun)
{
    __atomic_thread_fence(__ATOMIC_ACQUIRE);  // every byte read before the generation is read again
    return begun % 2 == 0 && __atomic_load_n(&generation, __ATOMIC_RELAXED) == begun;
}

}  // namespace smx::detail
