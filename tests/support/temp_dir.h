// A folder of its own under the system's temporary directory for one test, removed with it.
#pragma once

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace smx::test {

struct TempDir
{
    std::filesystem::path path;
    explicit TempDir(const std::string& tag = "smx_test")
    {
        static std::atomic<int> n{0};
        path = std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
        std::filesystem::remove_all(path);
        std::filesystem::create_directories(path);
    }
    ~TempDir() { std::filesystem::remove_all(path); }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;

    std::string file(const std::string& name) const { return (path / name).string(); }
    // Writes `text` to `name`, creating its folder; returns the file's path.
    std::string text(const std::string& name, const std::string& text) const
    {
        std::filesystem::create_directories((path / name).parent_path());
        std::ofstream(file(name)) << text;
        return file(name);
    }
};

}  // namespace smx::test
