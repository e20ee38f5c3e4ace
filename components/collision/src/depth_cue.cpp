// The depth-change cue (beyond the paper): see depth_cue.h.
#include <smx/collision/depth_cue.h>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smx::collision {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

void requireDepth(const cv::Mat& d, const char* what)
{
    if (d.empty()) throw std::invalid_argument(std::string("depth cue: the ") + what + " depth image is empty");
    if (d.type() != CV_32FC1)
        throw std::invalid_argument(std::string("depth cue: the ") + what +
                                    " depth image must be CV_32FC1 (metres), got type " + std::to_string(d.type()));
}

// Depth range over 3x3 (max - min of the valid pixels); NaN pixels count as far away.
cv::Mat localRange(const cv::Mat& z)
{
    cv::Mat hi, lo, filled = z.clone();
    filled.setTo(1e3f, z != z);
    cv::dilate(filled, hi, cv::Mat());
    cv::erode(filled, lo, cv::Mat());
    return hi - lo;
}

} // namespace

cv::Mat depthAtScale(const cv::Mat& depth, float scale)
{
    requireDepth(depth, "input");
    if (!(scale > 0 && scale <= 1)) throw std::invalid_argument("depth cue: scale must be in (0, 1]");
    cv::Mat valid = (depth == depth) & (depth > 0); // NaN != NaN
    cv::Mat z = depth.clone(), w;
    z.setTo(0, ~valid);
    valid.convertTo(w, CV_32F, 1.0 / 255);
    if (scale != 1.0f) {
        cv::resize(z, z, cv::Size(), scale, scale, cv::INTER_AREA);
        cv::resize(w, w, cv::Size(), scale, scale, cv::INTER_AREA);
    }
    cv::Mat out = z / cv::max(w, 1e-6f);
    out.setTo(kNaN, w < 0.5f);
    return out;
}

cv::Mat depthChange(const cv::Mat& prev, const cv::Mat& next, const cv::Mat& H, const cv::Mat& exclude, float fx,
                    float cx, float cy, const DepthCueParams& p, float model[3])
{
    requireDepth(prev, "earlier");
    requireDepth(next, "later");
    if (prev.size() != next.size()) throw std::invalid_argument("depth cue: the two depth images differ in size");
    if (!exclude.empty() && (exclude.size() != prev.size() || exclude.type() != CV_8UC1))
        throw std::invalid_argument("depth cue: the exclusion mask must be CV_8UC1 of the depth images' size");
    // The later depth where the scene point of each earlier pixel went (the ego-motion homography, as the
    // flow is compensated); linear interpolation, NaN next to missing pixels.
    cv::Mat warped;
    if (H.empty())
        warped = next;
    else
        cv::warpPerspective(next, warped, H, next.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP, cv::BORDER_CONSTANT,
                            cv::Scalar(kNaN));
    cv::Mat change = warped - prev;
    const cv::Mat rangePrev = localRange(prev), rangeNext = localRange(warped);
    for (int y = 0; y < change.rows; ++y) {
        auto* c = change.ptr<float>(y);
        const auto* a = rangePrev.ptr<float>(y);
        const auto* b = rangeNext.ptr<float>(y);
        for (int x = 0; x < change.cols; ++x)
            if (!(std::abs(c[x]) <= p.max_change) || a[x] > p.max_step || b[x] > p.max_step) c[x] = kNaN;
    }
    // The static scene's remaining change (a camera rotation changes depth by z (a + b x_n + c y_n) to first
    // order): least squares on a grid outside hand and region, refitted once without the outliers.
    model[0] = model[1] = model[2] = 0;
    for (int pass = 0; pass < 2; ++pass) {
        Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        int used = 0;
        for (int y = 1; y < change.rows; y += 3) {
            const auto* c = change.ptr<float>(y);
            const auto* z = prev.ptr<float>(y);
            const uint8_t* e = exclude.empty() ? nullptr : exclude.ptr<uint8_t>(y);
            for (int x = 1; x < change.cols; x += 3) {
                if (!std::isfinite(c[x]) || (e && e[x])) continue;
                const float xn = (x - cx) / fx, yn = (y - cy) / fx;
                const float predicted = z[x] * (model[0] + model[1] * xn + model[2] * yn);
                if (pass > 0 && std::abs(c[x] - predicted) > p.min_change) continue;
                const Eigen::Vector3d row(z[x], z[x] * xn, z[x] * yn);
                A += row * row.transpose();
                b += row * double(c[x]);
                ++used;
            }
        }
        if (used < 30) break;
        const Eigen::Vector3d m = A.ldlt().solve(b);
        if (!m.allFinite()) break;
        for (int k = 0; k < 3; ++k)
            model[k] = float(m[k]);
    }
    for (int y = 0; y < change.rows; ++y) {
        auto* c = change.ptr<float>(y);
        const auto* z = prev.ptr<float>(y);
        for (int x = 0; x < change.cols; ++x)
            c[x] -= z[x] * (model[0] + model[1] * (x - cx) / fx + model[2] * (y - cy) / fx);
    }
    return change;
}

cv::Mat changedPixels(const cv::Mat& change, const cv::Mat& prev, const DepthCueParams& p)
{
    const cv::Mat valid = change == change;
    cv::Mat v, c = change.clone();
    c.setTo(0, ~valid);
    valid.convertTo(v, CV_32F, 1.0 / 255);
    const cv::Size box(std::max(1, p.window), std::max(1, p.window));
    cv::Mat sum, weight;
    cv::boxFilter(c, sum, -1, box, cv::Point(-1, -1), false);
    cv::boxFilter(v, weight, -1, box, cv::Point(-1, -1), false);
    // The local gradient of the smoothed earlier depth (m per pixel), from its 3x3 range.
    cv::Mat z = prev.clone(), smooth, gradient;
    z.setTo(0, ~valid);
    cv::boxFilter(z, smooth, -1, box, cv::Point(-1, -1), false);
    smooth = smooth / cv::max(weight, 1e-6f);
    gradient = localRange(smooth) * 0.5f;
    cv::Mat changed(change.size(), CV_8U, cv::Scalar(0));
    for (int y = 0; y < change.rows; ++y) {
        const auto* s = sum.ptr<float>(y);
        const auto* w = weight.ptr<float>(y);
        const auto* g = gradient.ptr<float>(y);
        const auto* ok = valid.ptr<uint8_t>(y);
        auto* out = changed.ptr<uint8_t>(y);
        for (int x = 0; x < change.cols; ++x) {
            if (!ok[x] || w[x] < 0.5f * float(box.area())) continue;
            if (std::abs(s[x] / w[x]) > p.min_change + p.registration_px * std::min(g[x], p.max_step)) out[x] = 255;
        }
    }
    return changed;
}

void decideDepth(const cv::Mat& changed, const cv::Mat& change, const cv::Mat& handMask, const cv::Rect& region,
                 const DepthCueParams& p, float ratio_threshold, DepthCueResult& r)
{
    r.changed = r.changed_region = r.region_pixels = 0;
    r.collision = false;
    double sum = 0;
    for (int y = 0; y < changed.rows; ++y) {
        const auto* ch = changed.ptr<uint8_t>(y);
        const auto* dz = change.ptr<float>(y);
        const uint8_t* m = handMask.empty() ? nullptr : handMask.ptr<uint8_t>(y);
        const bool rowIn = y >= region.y && y < region.y + region.height;
        for (int x = 0; x < changed.cols; ++x) {
            if (m && m[x]) continue; // III-C: hand and arm in neither count
            const bool in = rowIn && x >= region.x && x < region.x + region.width;
            if (in && std::isfinite(dz[x])) ++r.region_pixels;
            if (!ch[x]) continue;
            ++r.changed;
            if (in) {
                ++r.changed_region;
                sum += dz[x];
            }
        }
    }
    r.mean_change = r.changed_region ? float(sum / r.changed_region) : 0.0f;
    // III-C's rule on the changed pixels: most of them in the region, and enough of the region.
    r.collision = r.changed > 0 && double(r.changed_region) / double(r.changed) > ratio_threshold &&
                  double(r.changed_region) >= p.min_region_fraction * double(std::max<uint32_t>(1, r.region_pixels));
}

} // namespace smx::collision
