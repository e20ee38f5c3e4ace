// plain_path.h's check of the space the zero-copy path needs, on real directories.
#include "plain_path.h"

#include <catch2/catch.hpp>

#include <limits>

using smx::detail::sharedMemoryProblem;

TEST_CASE("zero-copy space check: enough is no problem, too little and unreadable are named with the directory")
{
    CHECK(sharedMemoryProblem("/dev/shm", 0).empty());
    const std::string full = sharedMemoryProblem("/dev/shm", std::numeric_limits<uint64_t>::max());
    CHECK(full.find("/dev/shm has ") == 0);
    CHECK(full.find(" MiB free, the zero-copy path needs ") != std::string::npos);
    CHECK(full.find("SMX_ZERO_COPY=off") != std::string::npos);
    const std::string missing = sharedMemoryProblem("/nonexistent/smx", 1);
    CHECK(missing == "/nonexistent/smx cannot be read (No such file or directory)");
}
