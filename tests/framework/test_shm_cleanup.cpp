// dds::removeStaleSharedMemory on a directory of files made here in the shapes Fast DDS leaves in
// /dev/shm: what nobody maps or locks goes, what is mapped, locked, young or not Fast DDS's stays.
#include <smx/dds.h>

#include <catch2/catch.hpp>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace {

// A file of `bytes` bytes, its modification time `ageS` seconds ago.
void makeFile(const fs::path& p, size_t bytes, double ageS)
{
    const int fd = open(p.c_str(), O_CREAT | O_RDWR | O_TRUNC, 0644);
    REQUIRE(fd >= 0);
    REQUIRE(ftruncate(fd, static_cast<off_t>(bytes)) == 0);
    struct timespec times[2];
    clock_gettime(CLOCK_REALTIME, &times[0]);
    times[0].tv_sec -= static_cast<time_t>(ageS);
    times[1] = times[0];
    REQUIRE(futimens(fd, times) == 0);
    close(fd);
}

}  // namespace

TEST_CASE("stale shared memory: unmapped data-sharing pools and unlocked transport segments are removed, nothing else")
{
    const fs::path dir = fs::temp_directory_path() / ("smx_shm_cleanup_" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    makeFile(dir / "fast_datasharing_01.0f.dead_0.0.6.3", 4096, 60);
    makeFile(dir / "fast_datasharing_01.0f.live_0.0.6.3", 4096, 60);
    makeFile(dir / "fast_datasharing_01.0f.young_0.0.6.3", 4096, 0);
    makeFile(dir / "fastrtps_0123456789abcdef", 8192, 60);
    makeFile(dir / "fastrtps_0123456789abcdef_el", 0, 60);
    makeFile(dir / "fastrtps_fedcba9876543210", 8192, 60);
    makeFile(dir / "fastrtps_fedcba9876543210_el", 0, 60);
    makeFile(dir / "fastrtps_port7411", 512, 60);
    makeFile(dir / "fastrtps_port7411_el", 0, 60);
    makeFile(dir / "someone_elses", 100, 60);

    // A live pool: mapped by this process. A live segment: its lock held here.
    const int liveFd = open((dir / "fast_datasharing_01.0f.live_0.0.6.3").c_str(), O_RDWR);
    REQUIRE(liveFd >= 0);
    void* map = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_SHARED, liveFd, 0);
    REQUIRE(map != MAP_FAILED);
    const int lockFd = open((dir / "fastrtps_fedcba9876543210_el").c_str(), O_RDONLY);
    REQUIRE(lockFd >= 0);
    REQUIRE(flock(lockFd, LOCK_EX | LOCK_NB) == 0);

    const smx::dds::StaleSharedMemory removed = smx::dds::removeStaleSharedMemory(dir.string(), 5);
    CHECK(removed.files == 3);
    CHECK(removed.bytes == 4096 + 8192);
    CHECK_FALSE(fs::exists(dir / "fast_datasharing_01.0f.dead_0.0.6.3"));
    CHECK_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef"));
    CHECK_FALSE(fs::exists(dir / "fastrtps_0123456789abcdef_el"));
    for (const char* kept : {"fast_datasharing_01.0f.live_0.0.6.3", "fast_datasharing_01.0f.young_0.0.6.3",
                             "fastrtps_fedcba9876543210", "fastrtps_fedcba9876543210_el", "fastrtps_port7411",
                             "fastrtps_port7411_el", "someone_elses"}) {
        INFO(kept);
        CHECK(fs::exists(dir / kept));
    }

    // Once the pool is unmapped and the lock released, they go too.
    munmap(map, 4096);
    close(liveFd);
    close(lockFd);
    const smx::dds::StaleSharedMemory later = smx::dds::removeStaleSharedMemory(dir.string(), 5);
    CHECK(later.files == 3);
    CHECK_FALSE(fs::exists(dir / "fast_datasharing_01.0f.live_0.0.6.3"));
    CHECK_FALSE(fs::exists(dir / "fastrtps_fedcba9876543210"));
    fs::remove_all(dir);
}
