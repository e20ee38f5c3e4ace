#include "common.h"

#include <glob.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace smx::eval {

std::vector<std::string> globFiles(const std::string& pattern)
{
    std::vector<std::string> out;
    glob_t g{};
    if (::glob(pattern.c_str(), 0, nullptr, &g) == 0) {
        for (size_t i = 0; i < g.gl_pathc; ++i) {
            if (std::filesystem::is_regular_file(g.gl_pathv[i])) out.emplace_back(g.gl_pathv[i]);
        }
    }
    globfree(&g);
    std::sort(out.begin(), out.end());
    return out;
}

std::optional<LoadedScenes> loadScenes(const std::string& pattern, const std::string& defaultPattern)
{
    std::vector<std::string> files = globFiles(pattern);
    if (files.empty() && pattern == defaultPattern) files = globFiles(std::string(SMX_SOURCE_DIR) + "/" + pattern);
    if (files.empty()) {
        std::cerr << "smx eval: error: no scene file matches '" << pattern << "'\n";
        return std::nullopt;
    }
    LoadedScenes out;
    out.files = files;
    std::vector<simulator::Scene>& scenes = out.scenes;
    for (const std::string& f : files) {
        try {
            scenes.push_back(simulator::loadScene(f));
            if (scenes.back().name.empty()) scenes.back().name = std::filesystem::path(f).stem().string();
        } catch (const std::exception& e) {
            std::cerr << "smx eval: error: bad scene file " << f << ": " << e.what() << "\n";
            return std::nullopt;
        }
    }
    return out;
}

void progress(bool tty, size_t done, size_t total, const std::string& what)
{
    if (tty) {
        const size_t width = 20;
        const size_t filled = total ? done * width / total : width;
        std::string bar(filled, '#');
        bar += std::string(width - filled, '.');
        std::fprintf(stderr, "\r\033[K[%s] %zu/%zu %s", bar.c_str(), done, total, what.c_str());
        if (done == total) std::fprintf(stderr, "\n");
    } else if (done < total) {
        std::fprintf(stderr, "%zu/%zu %s\n", done + 1, total, what.c_str());
    }
    std::fflush(stderr);
}

double msSince(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v)
{
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

}  // namespace smx::eval
