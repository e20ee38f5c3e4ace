#include <smx/pcd_provider/rgbd_folder.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace smx::pcd_provider {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void failAt(const fs::path& file, size_t line, const std::string& what)
{
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + what);
}

// Calls `f(line number, tokens)` for each line of `file` that is neither blank nor a `#` comment.
void forEachLine(const fs::path& file, const std::function<void(size_t, const std::vector<std::string>&)>& f)
{
    std::ifstream in(file);
    if (!in) throw std::runtime_error("cannot read '" + file.string() + "'");
    std::string text;
    for (size_t line = 1; std::getline(in, text); ++line) {
        std::istringstream words(text);
        std::vector<std::string> tokens;
        for (std::string w; words >> w;)
            tokens.push_back(w);
        if (tokens.empty() || tokens[0][0] == '#') continue;
        f(line, tokens);
    }
}

bool parseNumber(const std::string& s, double& out)
{
    char* end = nullptr;
    out = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && std::isfinite(out);
}

struct Entry
{
    double stamp;
    std::string path;
};

// rgb.txt / depth.txt: `timestamp filename`, the file relative to `folder` and existing.
std::vector<Entry> readList(const fs::path& file, const fs::path& folder)
{
    std::vector<Entry> entries;
    forEachLine(file, [&](size_t line, const std::vector<std::string>& t) {
        if (t.size() != 2)
            failAt(file, line, "expected 'timestamp filename', got " + std::to_string(t.size()) + " fields");
        Entry e;
        if (!parseNumber(t[0], e.stamp)) failAt(file, line, "timestamp '" + t[0] + "' is not a number");
        const fs::path p = fs::path(t[1]).is_absolute() ? fs::path(t[1]) : folder / t[1];
        std::error_code ec;
        if (!fs::is_regular_file(p, ec)) failAt(file, line, "'" + p.string() + "' does not exist");
        e.path = p.string();
        entries.push_back(e);
    });
    return entries;
}

std::string seconds(double s)
{
    std::ostringstream o;
    o << s << " s";
    return o.str();
}

// TUM's associate.py: candidate pairs with |t_depth - t_rgb| < max_difference, taken closest first, each
// frame once; the matches in depth time order.
std::vector<RgbdFrame> associate(const std::vector<Entry>& depth, std::vector<Entry> rgb, double max_difference)
{
    std::sort(rgb.begin(), rgb.end(), [](const Entry& a, const Entry& b) { return a.stamp < b.stamp; });
    struct Candidate
    {
        double diff;
        size_t d, r;
    };
    std::vector<Candidate> candidates;
    for (size_t d = 0; d < depth.size(); ++d) {
        const double t = depth[d].stamp;
        auto it = std::lower_bound(rgb.begin(), rgb.end(), t - max_difference,
                                   [](const Entry& e, double s) { return e.stamp < s; });
        for (; it != rgb.end() && it->stamp <= t + max_difference; ++it)
            if (std::abs(t - it->stamp) < max_difference)
                candidates.push_back({std::abs(t - it->stamp), d, size_t(it - rgb.begin())});
    }
    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        return a.diff != b.diff ? a.diff < b.diff : a.d != b.d ? a.d < b.d : a.r < b.r;
    });
    std::vector<bool> depthUsed(depth.size()), rgbUsed(rgb.size());
    std::vector<std::pair<size_t, size_t>> matches;
    for (const auto& c : candidates) {
        if (depthUsed[c.d] || rgbUsed[c.r]) continue;
        depthUsed[c.d] = rgbUsed[c.r] = true;
        matches.emplace_back(c.d, c.r);
    }
    std::sort(matches.begin(), matches.end(), [&](const auto& a, const auto& b) {
        return depth[a.first].stamp != depth[b.first].stamp ? depth[a.first].stamp < depth[b.first].stamp
                                                            : a.first < b.first;
    });
    std::vector<RgbdFrame> frames;
    for (const auto& [d, r] : matches)
        frames.push_back({fs::path(depth[d].path).stem().string(), depth[d].stamp, rgb[r].path, depth[d].path});
    return frames;
}

std::map<std::string, std::string> pngsByName(const fs::path& dir)
{
    std::map<std::string, std::string> files;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
        if (e.is_regular_file() && e.path().extension() == ".png")
            files[e.path().filename().string()] = e.path().string();
    return files;
}

std::vector<RgbdFrame> pairByName(const fs::path& folder)
{
    const auto rgb = pngsByName(folder / "rgb"), depth = pngsByName(folder / "depth");
    std::vector<RgbdFrame> frames;
    for (const auto& [name, path] : depth) {
        const auto it = rgb.find(name);
        if (it == rgb.end()) continue;
        frames.push_back({fs::path(name).stem().string(), double(frames.size()), it->second, path});
    }
    if (frames.empty())
        throw std::runtime_error("RGB-D folder '" + folder.string() + "': no PNG in depth/ (" +
                                 std::to_string(depth.size()) + ") has a same-named PNG in rgb/ (" +
                                 std::to_string(rgb.size()) + ")");
    return frames;
}

bool isDir(const fs::path& p)
{
    std::error_code ec;
    return fs::is_directory(p, ec);
}

bool isFile(const fs::path& p)
{
    std::error_code ec;
    return fs::is_regular_file(p, ec);
}

std::string describe(const cv::Mat& m)
{
    const int bits[] = {8, 8, 16, 16, 32, 32, 64, 16};
    return std::to_string(bits[m.depth()]) + "-bit, " + std::to_string(m.channels()) + " channel(s)";
}

cv::Mat readImage(const std::string& path, const char* what)
{
    if (!isFile(path)) throw std::runtime_error(std::string(what) + " '" + path + "' does not exist");
    cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (m.empty()) throw std::runtime_error(std::string(what) + " '" + path + "' cannot be read as an image");
    return m;
}

} // namespace

bool isRgbdFolder(const std::string& path)
{
    const fs::path p(path);
    if (!isDir(p)) return false;
    return isFile(p / "rgb.txt") || isFile(p / "depth.txt") || (isDir(p / "rgb") && isDir(p / "depth"));
}

std::vector<RgbdFrame> listRgbdFolder(const std::string& folder, double max_difference)
{
    const fs::path p(folder);
    if (!(max_difference > 0))
        throw std::runtime_error("RGB-D folder '" + folder + "': max_difference " + seconds(max_difference) +
                                 " must be > 0");
    if (!isDir(p)) throw std::runtime_error("RGB-D folder '" + folder + "' does not exist");
    const bool hasRgbTxt = isFile(p / "rgb.txt"), hasDepthTxt = isFile(p / "depth.txt");
    if (!hasRgbTxt && !hasDepthTxt) {
        if (isDir(p / "rgb") && isDir(p / "depth")) return pairByName(p);
        throw std::runtime_error("'" + folder +
                                 "' is not an RGB-D folder (neither rgb.txt and depth.txt nor rgb/ and depth/)");
    }
    if (!hasRgbTxt || !hasDepthTxt)
        throw std::runtime_error("RGB-D folder '" + folder + "' has " + (hasRgbTxt ? "rgb.txt" : "depth.txt") +
                                 " but no " + (hasRgbTxt ? "depth.txt" : "rgb.txt"));
    const auto rgb = readList(p / "rgb.txt", p), depth = readList(p / "depth.txt", p);
    auto frames = associate(depth, rgb, max_difference);
    if (frames.empty())
        throw std::runtime_error("RGB-D folder '" + folder + "': no depth frame of depth.txt (" +
                                 std::to_string(depth.size()) + ") has a colour frame of rgb.txt (" +
                                 std::to_string(rgb.size()) + ") within " + seconds(max_difference));
    return frames;
}

RgbdIntrinsics readRgbdIntrinsics(const std::string& folder)
{
    RgbdIntrinsics k;
    const fs::path file = fs::path(folder) / "camera.txt";
    if (!isFile(file)) return k;
    const std::map<std::string, double*> keys{
        {"fx", &k.fx}, {"fy", &k.fy}, {"cx", &k.cx}, {"cy", &k.cy}, {"depth_scale", &k.depth_scale}};
    forEachLine(file, [&](size_t line, const std::vector<std::string>& t) {
        if (t.size() != 2) failAt(file, line, "expected 'key value', got " + std::to_string(t.size()) + " fields");
        const auto it = keys.find(t[0]);
        if (it == keys.end()) failAt(file, line, "unknown key '" + t[0] + "' (fx, fy, cx, cy, depth_scale)");
        if (!parseNumber(t[1], *it->second)) failAt(file, line, t[0] + " '" + t[1] + "' is not a number");
        if (t[0] != "cx" && t[0] != "cy" && !(*it->second > 0)) failAt(file, line, t[0] + " must be > 0");
    });
    return k;
}

void loadRgbdFrame(const RgbdFrame& frame, const RgbdIntrinsics& k, RgbdCloud& out)
{
    if (!(k.fx > 0 && k.fy > 0 && k.depth_scale > 0))
        throw std::runtime_error("RGB-D intrinsics: fx, fy and depth_scale must be > 0 (loading '" + frame.depth_path +
                                 "')");
    const cv::Mat colour = readImage(frame.rgb_path, "colour image");
    const cv::Mat depth = readImage(frame.depth_path, "depth image");
    if (colour.depth() != CV_8U || (colour.channels() != 1 && colour.channels() != 3 && colour.channels() != 4))
        throw std::runtime_error("colour image '" + frame.rgb_path + "' is not 8-bit grey, BGR or BGRA (" +
                                 describe(colour) + ")");
    if (depth.type() != CV_16UC1)
        throw std::runtime_error("depth image '" + frame.depth_path + "' is not 16-bit single-channel (" +
                                 describe(depth) + ")");
    if (colour.size() != depth.size())
        throw std::runtime_error("colour image '" + frame.rgb_path + "' is " + std::to_string(colour.cols) + "x" +
                                 std::to_string(colour.rows) + " but depth image '" + frame.depth_path + "' is " +
                                 std::to_string(depth.cols) + "x" + std::to_string(depth.rows));
    const int w = depth.cols, h = depth.rows, nc = colour.channels();
    out.width = uint32_t(w);
    out.height = uint32_t(h);
    out.xyz.assign(size_t(w) * h * 3, std::numeric_limits<float>::quiet_NaN());
    out.rgb.resize(size_t(w) * h * 3);
    for (int v = 0; v < h; ++v) {
        const uint16_t* d = depth.ptr<uint16_t>(v);
        const uint8_t* c = colour.ptr<uint8_t>(v);
        for (int u = 0; u < w; ++u) {
            const size_t i = 3 * (size_t(v) * w + u);
            const uint8_t* px = c + size_t(u) * nc; // OpenCV order: b g r (a), or grey
            out.rgb[i] = nc == 1 ? px[0] : px[2];
            out.rgb[i + 1] = nc == 1 ? px[0] : px[1];
            out.rgb[i + 2] = px[0];
            if (d[u] == 0) continue; // 0: no depth
            const double z = d[u] / k.depth_scale;
            // TUM RGB-D "File Formats" (pinhole back-projection): X = (u - cx) Z / fx, Y = (v - cy) Z / fy.
            out.xyz[i] = float((u - k.cx) * z / k.fx);
            out.xyz[i + 1] = float((v - k.cy) * z / k.fy);
            out.xyz[i + 2] = float(z);
        }
    }
}

} // namespace smx::pcd_provider
