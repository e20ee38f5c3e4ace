// dds::removeStaleSharedMemory (see dds.h).
#include <smx/dds.h>

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <ctime>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace smx::dds {

namespace {

std::vector<std::string> entries(const std::string& dir)
{
    std::vector<std::string> names;
    if (DIR* d = opendir(dir.c_str())) {
        while (dirent* e = readdir(d)) names.emplace_back(e->d_name);
        closedir(d);
    }
    return names;
}

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// The files of `dir` that some process of this PID namespace maps (/proc/<pid>/maps). `complete`
// becomes false when the maps of a process of ours (not init) could not be read.
std::set<std::string> mappedFiles(const std::string& dir, bool& complete)
{
    std::set<std::string> mapped;
    complete = true;
    const std::string prefix = dir + "/";
    for (const std::string& pid : entries("/proc")) {
        if (pid.empty() || !std::isdigit(static_cast<unsigned char>(pid[0]))) continue;
        std::ifstream maps("/proc/" + pid + "/maps");
        if (!maps) {
            // One of our own processes that we cannot read could map our files: then judge none. Those
            // of other users (root's daemons for a user, a sandbox's init) do not create ours.
            struct stat st {};
            if (stat(("/proc/" + pid).c_str(), &st) == 0 && st.st_uid == geteuid() && pid != "1") complete = false;
            continue;
        }
        for (std::string line; std::getline(maps, line);) {
            const size_t at = line.find(prefix);
            if (at != std::string::npos) mapped.insert(line.substr(at + prefix.size()));
        }
    }
    return mapped;
}

// Whether someone holds a flock on `path` (Fast DDS keeps one on a live segment's "_el" file).
bool locked(const std::string& path)
{
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return true;  // cannot tell: leave it
    const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0;
    if (!held) flock(fd, LOCK_UN);
    close(fd);
    return held;
}

bool isHex16(const std::string& s, size_t from)
{
    if (s.size() < from + 16) return false;
    for (size_t i = from; i < from + 16; ++i)
        if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

}  // namespace

StaleSharedMemory removeStaleSharedMemory(const std::string& dir, double minAgeS)
{
    StaleSharedMemory removed;
    const std::time_t now = std::time(nullptr);
    auto remove = [&](const std::string& name) {
        const std::string path = dir + "/" + name;
        struct stat st {};
        if (stat(path.c_str(), &st) != 0) return;
        if (st.st_uid != geteuid()) return;  // another user's: not ours to judge
        if (static_cast<double>(now - st.st_mtime) < minAgeS) return;
        if (unlink(path.c_str()) == 0) {
            ++removed.files;
            removed.bytes += static_cast<uint64_t>(st.st_size);
        }
    };
    const std::vector<std::string> names = entries(dir);
    bool complete = false;
    const std::set<std::string> mapped = mappedFiles(dir, complete);
    for (const std::string& name : names) {
        // A data-sharing pool is mapped by its writer as long as the writer lives (and by its readers).
        if (complete && startsWith(name, "fast_datasharing_") && !mapped.count(name)) remove(name);
        // A transport segment "fastrtps_<16 hex>", with its lock files "_el" and "_sl".
        if (startsWith(name, "fastrtps_") && name.size() == 9 + 16 + 3 && isHex16(name, 9) &&
            name.compare(25, 3, "_el") == 0 && !locked(dir + "/" + name)) {
            const std::string segment = name.substr(0, 25);
            if (mapped.count(segment)) continue;
            remove(segment);
            remove(segment + "_sl");
            remove(name);
        }
    }
    return removed;
}

}  // namespace smx::dds
