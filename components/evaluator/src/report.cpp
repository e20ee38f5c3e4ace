#include <smx/evaluator/report.h>

#include <smx/perception/hsv.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>
#include <unordered_set>

namespace smx::evaluator {

namespace {

void checkSize(const char* what, size_t actual, size_t expected)
{
    if (actual != expected) {
        throw std::invalid_argument(std::string(what) + " has " + std::to_string(actual) + " values, expected " +
                                    std::to_string(expected) + " for the image size");
    }
}

} // namespace

nlohmann::json toJson(const SegmentationScores& s)
{
    nlohmann::json regions = nlohmann::json::array();
    for (const RegionScore& r : s.regions) {
        regions.push_back({{"gt_label", r.gt_label},
                           {"gt_size", r.gt_size},
                           {"segment_label", r.segment_label},
                           {"segment_size", r.segment_size},
                           {"overlap", r.overlap},
                           {"ov", r.ov}});
    }
    return {{"defined", s.defined()},
            {"point_count", s.point_count},
            {"gt_region_count", s.gt_region_count},
            {"segment_count", s.segment_count},
            {"wov", s.wov},
            {"tp", s.tp},
            {"fp", s.fp},
            {"fn", s.fn},
            {"f_os", s.f_os},
            {"f_us", s.f_us},
            {"regions", regions}};
}

nlohmann::json toJson(const VerificationScores& v)
{
    return {{"verified_points", v.verified_points},
            {"matched_gt_label", v.matched_gt_label},
            {"gt_object_size", v.gt_object_size},
            {"overlap", v.overlap},
            {"coverage", v.coverage},
            {"false_positive_ratio", v.false_positive_ratio}};
}

nlohmann::json toJson(const PushRecord& p)
{
    nlohmann::json j = toJson(p.scores);
    j["object_id"] = p.object_id;
    j["hypothesis_id"] = p.hypothesis_id;
    j["pushes"] = p.pushes;
    j["verified"] = p.verified;
    return j;
}

std::vector<PushCurvePoint> pushCurve(const std::vector<PushRecord>& records)
{
    std::map<uint32_t, PushCurvePoint> byPushes;
    for (const PushRecord& r : records) {
        PushCurvePoint& p = byPushes[r.pushes];
        p.pushes = r.pushes;
        ++p.objects;
        p.mean_coverage += r.scores.coverage;
        p.mean_false_positive_ratio += r.scores.false_positive_ratio;
    }
    std::vector<PushCurvePoint> out;
    for (auto& [pushes, p] : byPushes) {
        p.mean_coverage /= double(p.objects);
        p.mean_false_positive_ratio /= double(p.objects);
        out.push_back(p);
    }
    return out;
}

nlohmann::json toJson(const std::vector<PushCurvePoint>& curve)
{
    nlohmann::json j = nlohmann::json::array();
    for (const PushCurvePoint& p : curve) {
        j.push_back({{"pushes", p.pushes},
                     {"objects", p.objects},
                     {"mean_coverage", p.mean_coverage},
                     {"mean_false_positive_ratio", p.mean_false_positive_ratio}});
    }
    return j;
}

cv::Vec3b paletteColour(Label label)
{
    if (label == 0) return {0, 0, 0};
    const double s = (label % 2) ? 0.85 : 0.6, v = (label % 3 == 0) ? 0.75 : 0.95;
    const auto c = perception::hsvToRgb(perception::labelHue(label), s, v);
    return {c[0], c[1], c[2]};
}

cv::Mat colourImage(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb)
{
    const size_t n = size_t(width) * height;
    checkSize("rgb", rgb.size(), 3 * n);
    cv::Mat img(int(height), int(width), CV_8UC3);
    for (size_t k = 0; k < n; ++k) {
        img.at<cv::Vec3b>(int(k / width), int(k % width)) = {rgb[3 * k + 2], rgb[3 * k + 1], rgb[3 * k]};
    }
    return img;
}

cv::Mat labelImage(uint32_t width, uint32_t height, const Labels& labels)
{
    const size_t n = size_t(width) * height;
    checkSize("labels", labels.size(), n);
    cv::Mat img(int(height), int(width), CV_8UC3);
    for (size_t k = 0; k < n; ++k) {
        const cv::Vec3b c = paletteColour(labels[k]);
        img.at<cv::Vec3b>(int(k / width), int(k % width)) = {c[2], c[1], c[0]};
    }
    return img;
}

cv::Mat verifiedOverlay(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb, const Labels& groundTruth,
                        const std::vector<uint32_t>& pointIndices, Label matchedGtLabel)
{
    const size_t n = size_t(width) * height;
    checkSize("ground truth labels", groundTruth.size(), n);
    cv::Mat img = colourImage(width, height, rgb) * 0.4;
    std::unordered_set<uint32_t> verified;
    for (const uint32_t i : pointIndices) {
        if (i >= n) {
            throw std::out_of_range("verifiedOverlay: point index " + std::to_string(i) + " is outside the image of " +
                                    std::to_string(n) + " points");
        }
        verified.insert(i);
    }
    for (size_t k = 0; k < n; ++k) {
        const bool onObject = matchedGtLabel != 0 && groundTruth[k] == matchedGtLabel;
        const bool isVerified = verified.count(uint32_t(k)) > 0;
        cv::Vec3b& px = img.at<cv::Vec3b>(int(k / width), int(k % width));
        if (isVerified && onObject)
            px = {0, 220, 0}; // BGR green
        else if (isVerified)
            px = {0, 0, 230}; // BGR red
        else if (onObject)
            px = {230, 90, 0}; // BGR blue
    }
    return img;
}

ReportWriter::ReportWriter(std::filesystem::path dir) : dir_(std::move(dir))
{
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec || !std::filesystem::is_directory(dir_)) {
        throw std::runtime_error("cannot create the report folder '" + dir_.string() + "'" +
                                 (ec ? ": " + ec.message() : ": it exists and is not a folder"));
    }
}

std::filesystem::path ReportWriter::writeJson(const std::string& fileName, const nlohmann::json& j) const
{
    const std::filesystem::path path = dir_ / fileName;
    const std::filesystem::path partial = dir_ / (fileName + ".partial");
    {
        std::ofstream out(partial);
        out << j.dump(2) << '\n';
        if (!out) throw std::runtime_error("cannot write the report file '" + partial.string() + "'");
    }
    // Written aside and renamed, so a reader never sees half a report.
    std::error_code ec;
    std::filesystem::rename(partial, path, ec);
    if (ec) throw std::runtime_error("cannot write the report file '" + path.string() + "': " + ec.message());
    return path;
}

std::filesystem::path ReportWriter::writeImage(const std::string& fileName, const cv::Mat& image) const
{
    const std::filesystem::path path = dir_ / fileName;
    bool ok = false;
    try {
        ok = !image.empty() && cv::imwrite(path.string(), image);
    } catch (const cv::Exception& e) {
        throw std::runtime_error("cannot write the picture '" + path.string() + "': " + e.what());
    }
    if (!ok) throw std::runtime_error("cannot write the picture '" + path.string() + "'");
    return path;
}

} // namespace smx::evaluator
