// Evaluation report: JSON (nlohmann) and PNG pictures (OpenCV) of plain data, written to a folder.
#pragma once

#include <smx/evaluator/measures.h>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace smx::evaluator {

// The measures of a verified object after a number of pushes (one point of Fig. 6 of the push paper).
struct PushRecord
{
    uint32_t object_id = 0;
    uint32_t hypothesis_id = 0;
    uint32_t pushes = 0;
    bool verified = false;
    VerificationScores scores;
};

// Fig. 6 of the push paper: mean coverage and false-positive ratio over all objects, per push count.
struct PushCurvePoint
{
    uint32_t pushes = 0;
    size_t objects = 0; // records with this push count
    double mean_coverage = 0;
    double mean_false_positive_ratio = 0;
};
// Sorted by push count.
std::vector<PushCurvePoint> pushCurve(const std::vector<PushRecord>& records);

nlohmann::json toJson(const SegmentationScores& s);
nlohmann::json toJson(const VerificationScores& v);
nlohmann::json toJson(const PushRecord& p);
nlohmann::json toJson(const std::vector<PushCurvePoint>& curve);

// A deterministic colour per label (RGB): 0 is black, others spread by the golden-ratio hue sequence.
cv::Vec3b paletteColour(Label label);

// Pictures, as BGR cv::Mat of height x width. Each throws std::invalid_argument when a vector has
// the wrong size for width x height.
// (a) the input colours; rgb holds 3 bytes per point.
cv::Mat colourImage(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb);
// (b) one palette colour per label.
cv::Mat labelImage(uint32_t width, uint32_t height, const Labels& labels);
// (c) the verified object over the darkened input: green = verified and on the matched object,
//     red = verified but not on it (false positive), blue = on the matched object but missed.
cv::Mat verifiedOverlay(uint32_t width, uint32_t height, const std::vector<uint8_t>& rgb, const Labels& groundTruth,
                        const std::vector<uint32_t>& pointIndices, Label matchedGtLabel);

// Writes files into one folder, created (with parents) if missing.
class ReportWriter
{
  public:
    // Throws std::runtime_error naming the folder when it cannot be created or is not a folder.
    explicit ReportWriter(std::filesystem::path dir);
    const std::filesystem::path& dir() const { return dir_; }
    // Each returns the written file's path; throws std::runtime_error naming the file on failure.
    std::filesystem::path writeJson(const std::string& fileName, const nlohmann::json& j) const;
    std::filesystem::path writeImage(const std::string& fileName, const cv::Mat& image) const;

  private:
    std::filesystem::path dir_;
};

} // namespace smx::evaluator
